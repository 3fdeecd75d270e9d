"""MagicaVoxel .vox reading and writing (RIFF-style chunks; see ephtracy/voxel-model).

Models come out as uint8 arrays indexed [x, y, z] with y up. MagicaVoxel is
right-handed with z up (its gravity direction) and looks at a model's front
along +y; ours is right-handed with y up, so a file's (x, y, z) is our
(x, z, -y): a turn, never a mirror, and a model's front faces +z, where a
camera at yaw 0 looks from. 0 is empty, anything else a palette index; a palette
is a (256, 4) RGBA array where entry i of the file's RGBA chunk is index
i + 1. Files with a scene graph (nTRN, nGRP, nSHP) give one model per shape
instance, rotated by and positioned at its accumulated transform; LAYR and
MATL are read (hidden layers and nodes are left out; every model carries the
file's materials, by palette index); Teardown's TDCZ (a model's size, then a
zlib stream of all its cells, x fastest, then y, then z) is read in place of
XYZI; unknown chunks are skipped. `write_vox` writes a box, its palette and,
when given, MATL chunks: one model, or for a box wider than 256 several
models placed by a scene graph.

Every malformed input raises VoxFormatError, whose message names the file,
and the chunk and byte where the reader gave up: a truncated chunk, a
translation that is not three 32-bit integers, a rotation byte that is not a
rotation (its two stored rows must name two different axes), and the
bounds below.

A scene graph is walked from its roots with the path that led to each node,
so a node that contains itself, directly or through others, is refused
instead of walked forever, as is a path more than MAX_DEPTH nodes long.

A small file can still ask for a lot: a group of 200 children that all lead
to one 256³ model is about 1 KB and 3.4 billion cells. So the reader costs
what the file holds, not what it declares. A model is kept as the voxels it
lists (`VoxPart`: cells and palette indices), each distinct model and
rotation is turned once and shared by all its instances, and before any
part is made the reader refuses (VoxFormatError) a file past any of:
MAX_CELLS (2^28) cells in its models' SIZE chunks together or in its placed
instances' boxes together; MAX_VOXELS (2^20) voxels in its models together
or placed by its instances together (a Teardown model's are counted as it
is inflated, one model at a time); MAX_INSTANCES (2^14) placed instances.
The box around the whole scene is not bounded: two voxels far apart are two
voxels (`read_vox_scene`; an import writes them chunk by chunk, see
`voxedit.storage.vox_import`), and only `read_vox`, which gives each part
as a box of cells, makes boxes: one per part, MAX_CELLS cells at most in
all. The walk itself stops after MAX_NODES_WALKED node visits, since nodes
shared by many groups are visited once per path.

The .vox reader is written here rather than taken from PyPI: the format is
small and stable, and the packages there either lack the scene graph or
bring heavy dependencies.
"""

from __future__ import annotations

import reprlib
import struct
import zlib
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import NamedTuple

import numpy as np

MAX_SIDE = 256
VERSION = 150
MAX_DEPTH = 64  # nodes on one path from a root of the scene graph
MAX_CELLS = 2**28  # cells of all models' SIZE chunks, and of all placed instances' boxes (see above)
MAX_VOXELS = 2**20  # voxels all models hold, and voxels all placed instances place
MAX_INSTANCES = 2**14  # models placed (shape instances of a scene graph, or models of a file without one)
MAX_NODES_WALKED = 2**18
_IDENTITY = ((0, 1, 2), (1, 1, 1))  # a rotation as (column, sign) of each row's one non-zero entry

# MagicaVoxel's default palette, used when a file has no RGBA chunk: 0xAABBGGRR per index
_DEFAULT_PALETTE_WORDS = """
00000000 ffffffff ffccffff ff99ffff ff66ffff ff33ffff ff00ffff ffffccff ffccccff ff99ccff ff66ccff ff33ccff ff00ccff
ffff99ff ffcc99ff ff9999ff ff6699ff ff3399ff ff0099ff ffff66ff ffcc66ff ff9966ff ff6666ff ff3366ff ff0066ff ffff33ff
ffcc33ff ff9933ff ff6633ff ff3333ff ff0033ff ffff00ff ffcc00ff ff9900ff ff6600ff ff3300ff ff0000ff ffffffcc ffccffcc
ff99ffcc ff66ffcc ff33ffcc ff00ffcc ffffcccc ffcccccc ff99cccc ff66cccc ff33cccc ff00cccc ffff99cc ffcc99cc ff9999cc
ff6699cc ff3399cc ff0099cc ffff66cc ffcc66cc ff9966cc ff6666cc ff3366cc ff0066cc ffff33cc ffcc33cc ff9933cc ff6633cc
ff3333cc ff0033cc ffff00cc ffcc00cc ff9900cc ff6600cc ff3300cc ff0000cc ffffff99 ffccff99 ff99ff99 ff66ff99 ff33ff99
ff00ff99 ffffcc99 ffcccc99 ff99cc99 ff66cc99 ff33cc99 ff00cc99 ffff9999 ffcc9999 ff999999 ff669999 ff339999 ff009999
ffff6699 ffcc6699 ff996699 ff666699 ff336699 ff006699 ffff3399 ffcc3399 ff993399 ff663399 ff333399 ff003399 ffff0099
ffcc0099 ff990099 ff660099 ff330099 ff000099 ffffff66 ffccff66 ff99ff66 ff66ff66 ff33ff66 ff00ff66 ffffcc66 ffcccc66
ff99cc66 ff66cc66 ff33cc66 ff00cc66 ffff9966 ffcc9966 ff999966 ff669966 ff339966 ff009966 ffff6666 ffcc6666 ff996666
ff666666 ff336666 ff006666 ffff3366 ffcc3366 ff993366 ff663366 ff333366 ff003366 ffff0066 ffcc0066 ff990066 ff660066
ff330066 ff000066 ffffff33 ffccff33 ff99ff33 ff66ff33 ff33ff33 ff00ff33 ffffcc33 ffcccc33 ff99cc33 ff66cc33 ff33cc33
ff00cc33 ffff9933 ffcc9933 ff999933 ff669933 ff339933 ff009933 ffff6633 ffcc6633 ff996633 ff666633 ff336633 ff006633
ffff3333 ffcc3333 ff993333 ff663333 ff333333 ff003333 ffff0033 ffcc0033 ff990033 ff660033 ff330033 ff000033 ffffff00
ffccff00 ff99ff00 ff66ff00 ff33ff00 ff00ff00 ffffcc00 ffcccc00 ff99cc00 ff66cc00 ff33cc00 ff00cc00 ffff9900 ffcc9900
ff999900 ff669900 ff339900 ff009900 ffff6600 ffcc6600 ff996600 ff666600 ff336600 ff006600 ffff3300 ffcc3300 ff993300
ff663300 ff333300 ff003300 ffff0000 ffcc0000 ff990000 ff660000 ff330000 ff0000ee ff0000dd ff0000bb ff0000aa ff000088
ff000077 ff000055 ff000044 ff000022 ff000011 ff00ee00 ff00dd00 ff00bb00 ff00aa00 ff008800 ff007700 ff005500 ff004400
ff002200 ff001100 ffee0000 ffdd0000 ffbb0000 ffaa0000 ff880000 ff770000 ff550000 ff440000 ff220000 ff110000 ffeeeeee
ffdddddd ffbbbbbb ffaaaaaa ff888888 ff777777 ff555555 ff444444 ff222222 ff111111
"""


def default_palette() -> np.ndarray:
    """MagicaVoxel's default palette as (256, 4) RGBA bytes, indexed by palette index."""
    words = np.array([int(w, 16) for w in _DEFAULT_PALETTE_WORDS.split()], np.uint32)
    return words.astype("<u4").view(np.uint8).reshape(256, 4).copy()


class VoxFormatError(ValueError):
    """The file is not a .vox file or is damaged; the message says where."""


class VoxModel(tuple):
    """One model as (voxels, palette), with where the scene graph puts it.

    `position` is the world cell (x, y, z, y up) of voxels[0, 0, 0]; `name`
    and `layer` come from the scene graph when there is one. `materials`
    holds the file's MATL chunks: palette index -> its properties (strings,
    as the file has them: "_type" "_emit", "_glass", ..., "_emit", "_trans",
    "_alpha", ...); every model of a file shares its palette and materials.
    """

    def __new__(
        cls,
        voxels: np.ndarray,
        palette: np.ndarray,
        position=(0, 0, 0),
        name: str = "",
        layer: int = -1,
        materials: dict | None = None,
    ):
        model = super().__new__(cls, (voxels, palette))
        model.position = tuple(int(v) for v in position)
        model.name = name
        model.layer = layer
        model.materials = {} if materials is None else materials
        return model

    @property
    def voxels(self) -> np.ndarray:
        return self[0]

    @property
    def palette(self) -> np.ndarray:
        return self[1]


@dataclass(frozen=True, eq=False)
class VoxPart:
    """A model turned into place, as the voxels it holds: `coords` (3, n) int16, the x, y and z (ours, y up)
    of each voxel's cell within a box of `shape`, each cell once, and `values` (n,) uint8 their palette
    indices (never 0).

    Kept as voxels rather than a box of cells, so a part costs what its file lists."""

    shape: tuple[int, int, int]
    coords: np.ndarray
    values: np.ndarray

    def dense(self) -> np.ndarray:
        """The part as a box of palette indices, 0 where it has no voxel."""
        voxels = np.zeros(self.shape, np.uint8)
        voxels[tuple(self.coords)] = self.values
        return voxels


class VoxInstance(NamedTuple):
    """One placed model: the index of its part and the cell (ours, y up) of the part's [0, 0, 0]."""

    part: int
    position: tuple[int, int, int]
    name: str = ""
    layer: int = -1


@dataclass(frozen=True, eq=False)
class VoxScene:
    """What a .vox file shows: its parts, the instances that place them (in file order: a later one covers
    an earlier one where both have a voxel), its (256, 4) RGBA palette and its materials."""

    parts: list[VoxPart]
    instances: list[VoxInstance]
    palette: np.ndarray
    materials: dict


@dataclass
class _Model:
    """A model as its file lists it: voxel cells (3, n) uint8, the x, y and z of the file (z up) of each
    voxel, each cell once, and their palette indices (never 0)."""

    coords: np.ndarray
    values: np.ndarray


@dataclass
class _Scene:
    sizes: list = field(default_factory=list)
    models: list = field(default_factory=list)  # _Model of each SIZE chunk, in file order
    voxels: int = 0  # voxels the models hold so far (declared, for XYZI)
    palette: np.ndarray | None = None
    nodes: dict = field(default_factory=dict)  # node id -> ("T"|"G"|"S", data)
    hidden_layers: set = field(default_factory=set)
    materials: dict = field(default_factory=dict)


def read_vox(path) -> list[VoxModel]:
    """Every model of a .vox file, placed by its scene graph when it has one. The instances of one part
    share one read-only box of cells."""
    scene = read_vox_scene(path)
    boxes: dict[int, np.ndarray] = {}
    models = []
    for part, position, name, layer in scene.instances:
        if part not in boxes:
            boxes[part] = scene.parts[part].dense()
            boxes[part].flags.writeable = False
        models.append(VoxModel(boxes[part], scene.palette, position, name, layer, scene.materials))
    return models


def read_vox_scene(path) -> VoxScene:
    """The parts and placed instances of a .vox file (its scene graph applied), within the bounds above."""
    scene = _read_chunks(path)
    palette = scene.palette if scene.palette is not None else default_palette()
    if scene.nodes:
        parts, instances = _placed_parts(scene, str(path))
    else:
        _check_instances(len(scene.models), str(path))
        parts = [_turn(model, size, _IDENTITY) for model, size in zip(scene.models, scene.sizes)]
        instances = [VoxInstance(i, (0, 0, 0)) for i in range(len(parts))]
    return VoxScene(parts, instances, palette, scene.materials)


def _read_chunks(path) -> _Scene:
    """The chunks of a .vox file that the reader knows, read into a scene (its models, nodes, palette)."""
    data = Path(path).read_bytes()
    if len(data) < 8 or data[:4] != b"VOX ":
        raise VoxFormatError(f"{path} is not a MagicaVoxel file (no 'VOX ' header)")
    scene = _Scene()
    reader = _Reader(data, 8, len(data), str(path))
    cid, content, children = reader.chunk()
    if cid != b"MAIN":
        raise VoxFormatError(f"{path}: the first chunk is {cid!r}, not MAIN")
    inner = _Reader(data, children[0], children[1], f"{path}: MAIN's children")
    chunks = []
    while not inner.done():
        start = inner.offset
        cid, content, _ = inner.chunk()
        if cid in _CHUNK_READERS:
            chunks.append((cid, content, f"{path}: the {cid.decode()} chunk at byte {start}"))
    _check_cells([_Reader(data, *content, name) for cid, content, name in chunks if cid == b"SIZE"])
    for cid, content, name in chunks:
        _CHUNK_READERS[cid](scene, _Reader(data, *content, name))
    if len(scene.sizes) != len(scene.models):
        raise VoxFormatError(f"{path}: {len(scene.sizes)} SIZE chunks but {len(scene.models)} XYZI or TDCZ chunks")
    return scene


class _Reader:
    """Little-endian reads within [offset, end) of the file, with errors that say where."""

    def __init__(self, data: bytes, offset: int, end: int, name: str):
        self.data, self.offset, self.end, self.name = data, offset, end, name

    def done(self) -> bool:
        return self.offset >= self.end

    def take(self, n: int) -> bytes:
        if n < 0 or self.offset + n > self.end:
            raise VoxFormatError(f"{self.name}: truncated at byte {self.offset}")
        chunk = self.data[self.offset : self.offset + n]
        self.offset += n
        return chunk

    def int32(self) -> int:
        return struct.unpack("<i", self.take(4))[0]

    def string(self) -> str:
        return self.take(self.int32()).decode("utf-8", "replace")

    def rest(self) -> bytes:
        return self.take(self.end - self.offset)

    def dict(self) -> dict[str, str]:
        return {self.string(): self.string() for _ in range(self.int32())}

    def chunk(self):
        start = self.offset
        cid = self.take(4)
        n, m = self.int32(), self.int32()
        if n < 0 or m < 0 or self.offset + n + m > self.end:
            name = cid.decode("ascii", "replace")
            raise VoxFormatError(
                f"{self.name}: the {name} chunk at byte {start} holds {n} bytes and {m} bytes of children, "
                f"past the end at byte {self.end}: the file is cut short or damaged"
            )
        content = (self.offset, self.offset + n)
        children = (content[1], content[1] + m)
        self.offset = children[1]
        return cid, content, children


def _check_cells(sizes: list[_Reader]) -> None:
    """Refuse a file whose SIZE chunks together ask for more than MAX_CELLS cells, before any model is made."""
    cells = 0
    for r in sizes:
        size = _size(r)
        cells += size[0] * size[1] * size[2]
        if cells > MAX_CELLS:
            raise VoxFormatError(f"{r.name}: the models hold more than {MAX_CELLS} cells, past what is read")


def _size(r: _Reader) -> tuple[int, int, int]:
    size = (r.int32(), r.int32(), r.int32())
    if not all(0 < s <= MAX_SIDE for s in size):
        raise VoxFormatError(f"{r.name}: model size {size} is outside 1..{MAX_SIDE}")
    return size


def _read_size(scene: _Scene, r: _Reader) -> None:
    scene.sizes.append(_size(r))


def _read_xyzi(scene: _Scene, r: _Reader) -> None:
    """A model's voxel records (x, y, z, index): those inside its size, the last record of a cell winning,
    as when they are written into the box in order (index 0 empties a cell)."""
    _expect_model(scene, r)
    count = r.int32()
    _count_voxels(scene, count, r.name)
    xyzi = np.frombuffer(r.take(4 * count), np.uint8).reshape(count, 4)
    size = scene.sizes[-1]
    xyzi = xyzi[(xyzi[:, 0] < size[0]) & (xyzi[:, 1] < size[1]) & (xyzi[:, 2] < size[2])]
    cells = np.ravel_multi_index(tuple(xyzi[:, :3].T), size)
    cells, last = np.unique(cells[::-1], return_index=True)
    values = xyzi[::-1][last, 3]
    filled = values != 0
    coords = np.array(np.unravel_index(cells[filled], size), np.uint8).reshape(3, -1)
    scene.models.append(_Model(coords, values[filled]))


def _count_voxels(scene: _Scene, count: int, where: str) -> None:
    """Add a model's voxels to the file's, refusing the file past MAX_VOXELS before they are read."""
    scene.voxels += count
    if scene.voxels > MAX_VOXELS:
        raise VoxFormatError(f"{where}: the models hold more than {MAX_VOXELS:,} voxels, past what is read")


def _read_tdcz(scene: _Scene, r: _Reader) -> None:
    """Teardown's compressed model; its stream may end on a sync flush, without a final block."""
    _expect_model(scene, r)
    size = (r.int32(), r.int32(), r.int32())
    if size != scene.sizes[-1]:
        raise VoxFormatError(f"{r.name}: its size {size} is not its SIZE chunk's {scene.sizes[-1]}")
    volume = size[0] * size[1] * size[2]
    try:
        cells = zlib.decompressobj().decompress(r.rest(), volume)  # never more than the model holds
    except zlib.error as error:
        raise VoxFormatError(f"{r.name}: {error}") from error
    if len(cells) != volume:
        raise VoxFormatError(f"{r.name}: its stream holds {len(cells)} of the model's {volume} cells")
    stream = np.frombuffer(cells, np.uint8)
    _count_voxels(scene, int(np.count_nonzero(stream)), r.name)
    filled = np.flatnonzero(stream)  # in stream order: x fastest
    coords = np.empty((3, len(filled)), np.uint8)
    rest, coords[0] = np.divmod(filled, size[0])
    coords[2], coords[1] = np.divmod(rest, size[1])
    scene.models.append(_Model(coords, stream[filled]))


def _expect_model(scene: _Scene, r: _Reader) -> None:
    if len(scene.sizes) != len(scene.models) + 1:
        raise VoxFormatError(f"{r.name}: a model without a SIZE chunk before it")


def _read_rgba(scene: _Scene, r: _Reader) -> None:
    entries = np.frombuffer(r.take(1024), np.uint8).reshape(256, 4)
    palette = np.zeros((256, 4), np.uint8)
    palette[1:] = entries[:255]
    scene.palette = palette


def _read_transform(scene: _Scene, r: _Reader) -> None:
    node, attributes = r.int32(), r.dict()
    child, _reserved, layer, frames = r.int32(), r.int32(), r.int32(), r.int32()
    frame = r.dict() if frames > 0 else {}
    translation = _translation(frame.get("_t", "0 0 0"), r.name)
    rotation = _rotation(frame.get("_r", "4"), r.name)
    scene.nodes[node] = ("T", (child, layer, translation, rotation, attributes))


def _translation(text: str, where: str) -> tuple[int, int, int]:
    """The `_t` of a frame: three int32s separated by spaces."""
    try:
        translation = tuple(int(v) for v in text.split())
    except ValueError:
        translation = ()
    if len(translation) != 3 or not all(-(2**31) <= v < 2**31 for v in translation):
        raise VoxFormatError(f"{where}: translation {reprlib.repr(text)} is not three 32-bit integers")
    return translation


def _read_group(scene: _Scene, r: _Reader) -> None:
    node, attributes = r.int32(), r.dict()
    scene.nodes[node] = ("G", ([r.int32() for _ in range(r.int32())], attributes))


def _read_shape(scene: _Scene, r: _Reader) -> None:
    node, attributes = r.int32(), r.dict()
    models = []
    for _ in range(r.int32()):
        models.append(r.int32())
        r.dict()
    scene.nodes[node] = ("S", (models, attributes))


def _read_layer(scene: _Scene, r: _Reader) -> None:
    layer, attributes = r.int32(), r.dict()
    if attributes.get("_hidden") == "1":
        scene.hidden_layers.add(layer)


def _read_material(scene: _Scene, r: _Reader) -> None:
    material = r.int32()
    scene.materials[material] = r.dict()


_CHUNK_READERS = {
    b"SIZE": _read_size,
    b"XYZI": _read_xyzi,
    b"TDCZ": _read_tdcz,
    b"RGBA": _read_rgba,
    b"nTRN": _read_transform,
    b"nGRP": _read_group,
    b"nSHP": _read_shape,
    b"LAYR": _read_layer,
    b"MATL": _read_material,
}


def _rotation(text: str, where: str) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The `_r` of a frame, a ROTATION byte, as a signed permutation: for each row of its 3x3 matrix, the
    column of the row's one non-zero entry and that entry's sign.

    Bits 0-1 and 2-3 name the axes of the first two rows and the third row
    takes the one left, so only 6 x 8 of the 128 values are rotations: two
    rows naming one axis would squash the model flat.
    """
    try:
        bits = int(text)
    except ValueError:
        bits = -1
    first, second = bits & 3, (bits >> 2) & 3
    if not 0 <= bits < 128 or first == 3 or second == 3 or first == second:
        raise VoxFormatError(f"{where}: rotation {reprlib.repr(text)} is not a rotation")
    signs = tuple(-1 if bits >> sign_bit & 1 else 1 for sign_bit in (4, 5, 6))
    return (first, second, 3 - first - second), signs


def _placed_parts(scene: _Scene, where: str) -> tuple[list[VoxPart], list[VoxInstance]]:
    """The parts (each distinct model and rotation, turned once) and the visible shape instances placing
    them, once the file's asks are within bounds."""
    found = _instances(scene, where)
    sizes = [int(np.prod(size)) for size in scene.sizes]
    cells = sum(sizes[model] for model, *_ in found)
    if cells > MAX_CELLS:
        raise VoxFormatError(f"{where}: the scene places {cells} cells, past the {MAX_CELLS} that are read")
    voxels = sum(len(scene.models[model].values) for model, *_ in found)
    if voxels > MAX_VOXELS:
        raise VoxFormatError(f"{where}: the scene places {voxels:,} voxels, past the {MAX_VOXELS:,} that are read")
    parts: list[VoxPart] = []
    anchors: dict = {}  # (model, rotation) -> (its part, the offsets of its corner from the translation)
    instances = []
    for model, (tx, ty, tz), rotation, name, layer in found:
        anchor = anchors.get((model, rotation))
        if anchor is None:
            anchor = anchors[model, rotation] = (len(parts), _anchor(scene.sizes[model], rotation))
            parts.append(_turn(scene.models[model], scene.sizes[model], rotation))
        part, (dx, dz, dy) = anchor
        instances.append(VoxInstance(part, (tx + dx, tz + dz, dy - ty), name, layer))
    return parts, instances


def _check_instances(count: int, where: str) -> None:
    if count > MAX_INSTANCES:
        raise VoxFormatError(f"{where}: the file places more than {MAX_INSTANCES:,} models, past what is read")


def _instances(scene: _Scene, where: str) -> list:
    """(model, translation, rotation, name, layer) of each visible shape instance, from the roots down.

    Translations add up and rotations compose along the path (file axes). The graph is checked first
    (`_instance_counts`), so the walk only goes where instances are, in plain integers."""
    children = {
        c
        for kind, data in scene.nodes.values()
        for c in (data[0] if kind == "G" else (data[0],) if kind == "T" else ())
    }
    roots = [n for n, (kind, _) in scene.nodes.items() if kind == "T" and n not in children] or [0]
    below = _instance_counts(scene, roots, where)
    stack = [(root, (0, 0, 0), _IDENTITY, "", -1) for root in roots]
    instances = []
    while stack:
        node, translation, rotation, name, layer = stack.pop()
        if not below[node]:
            continue
        kind, data = scene.nodes[node]
        if kind == "T":
            child, node_layer, t, r, attributes = data
            turned = _turned(rotation, t)
            moved = (translation[0] + turned[0], translation[1] + turned[1], translation[2] + turned[2])
            stack.append((child, moved, _compose(rotation, r), attributes.get("_name", name), node_layer))
        elif kind == "G":
            stack.extend((c, translation, rotation, name, layer) for c in reversed(data[0]))
        else:
            instances.extend((m, translation, rotation, name, layer) for m in data[0] if 0 <= m < len(scene.models))
    return instances


def _instance_counts(scene: _Scene, roots: list, where: str) -> dict[int, int]:
    """How many instances the walk finds under each node it reaches, worked out once per node rather than
    once per path; refuses a node that contains itself, a path more than MAX_DEPTH nodes long, a walk of
    more than MAX_NODES_WALKED steps (a shared node is a step on every path to it) and more than
    MAX_INSTANCES instances, before a step of the walk is taken."""
    below: dict[int, int] = {}
    steps: dict[int, int] = {}  # visits of the walk from each node down, counted up to the bound
    height: dict[int, int] = {}  # nodes on the longest path from each node down
    path: set[int] = set()

    def count(node: int, depth: int) -> None:
        if node in path:
            raise VoxFormatError(f"{where}: scene node {node} contains itself")
        if node not in below:
            if depth > MAX_DEPTH:
                raise VoxFormatError(f"{where}: the scene graph is deeper than {MAX_DEPTH} nodes")
            path.add(node)
            nodes = _walked_children(scene, node)
            for child in nodes:
                count(child, depth + 1)
            path.discard(node)
            below[node] = min(MAX_INSTANCES + 1, _shapes(scene, node) + sum(below[c] for c in nodes))
            steps[node] = min(MAX_NODES_WALKED + 1, 1 + sum(steps[c] for c in nodes))
            height[node] = 1 + max((height[c] for c in nodes), default=0)
        if depth + height[node] - 1 > MAX_DEPTH:
            raise VoxFormatError(f"{where}: the scene graph is deeper than {MAX_DEPTH} nodes")

    for root in roots:
        count(root, 1)
    if sum(steps[root] for root in roots) > MAX_NODES_WALKED:
        raise VoxFormatError(f"{where}: the scene graph takes more than {MAX_NODES_WALKED} steps to walk")
    _check_instances(sum(below[root] for root in roots), where)
    return below


def _walked_children(scene: _Scene, node: int) -> list[int]:
    """The nodes the walk goes on to from `node`: a visible transform's child, a group's children."""
    kind, data = scene.nodes.get(node, (None, None))
    if kind == "T":
        child, layer, _, _, attributes = data
        return [] if attributes.get("_hidden") == "1" or layer in scene.hidden_layers else [child]
    return list(data[0]) if kind == "G" else []


def _shapes(scene: _Scene, node: int) -> int:
    """The instances a shape node places itself: the models it lists that the file has."""
    kind, data = scene.nodes.get(node, (None, None))
    return sum(0 <= m < len(scene.models) for m in data[0]) if kind == "S" else 0


def _turned(rotation, vector) -> tuple[int, int, int]:
    """R v for a rotation R as (columns, signs)."""
    (c0, c1, c2), (s0, s1, s2) = rotation
    return s0 * vector[c0], s1 * vector[c1], s2 * vector[c2]


@cache
def _compose(outer, inner):
    """The rotation outer @ inner, both as (columns, signs); there are only 48 rotations, so it is cached."""
    (columns, signs), (inner_columns, inner_signs) = outer, inner
    return tuple(inner_columns[c] for c in columns), tuple(s * inner_signs[c] for c, s in zip(columns, signs))


def _anchor(size, rotation) -> tuple[int, int, int]:
    """Where a model of `size` turned by `rotation` has its corner, from its translation t: our cell (y up)
    of its [0, 0, 0] is (t.x + dx, t.z + dz, dy - t.y) for the (dx, dz, dy) returned.

    As MagicaVoxel places them: cell v goes to floor(R (v + 0.5 - size // 2)) + t, the cell's centre
    turned; so on an axis the rotation flips, a cell lands one lower than R (v - size // 2) + t. The
    file's box [lo, lo + turned size) is ours with x, z = the file's x, y and our z in [-hi, -lo) of its y."""
    columns, signs = rotation
    turned = [size[c] for c in columns]
    low = [-(side // 2) if s > 0 else side // 2 - side for side, s in zip(turned, signs)]
    return low[0], low[2], -low[1] - turned[1]


def _turn(model: _Model, size, rotation) -> VoxPart:
    """A model's voxels turned by `rotation` (axes swapped, then flipped) and taken into our axes: the
    file's (x, y, z) of the turned box is our (x, z, height - 1 - y), a turn, never a mirror."""
    columns, signs = rotation
    turned = [size[c] for c in columns]
    ours = np.empty(model.coords.shape, np.int16)
    for axis, ours_axis in enumerate((0, 2, 1)):
        ours[ours_axis] = model.coords[columns[axis]]
        if (signs[axis] < 0) != (axis == 1):  # flipped by the rotation, or not, against the file's y
            np.subtract(turned[axis] - 1, ours[ours_axis], out=ours[ours_axis])
    return VoxPart((turned[0], turned[2], turned[1]), ours, model.values)


def _z_up(model: np.ndarray) -> np.ndarray:
    """Our model in the file's axes ([x, y, z], z up): our [x, y, z] is the file's [x, -z, y]."""
    return model[:, :, ::-1].transpose(0, 2, 1)


def write_vox(path, voxels: np.ndarray, palette: np.ndarray, materials: dict | None = None) -> int:
    """Write a box of voxels ([x, y, z] with y up, 0 empty; y at most 256 high) and its (256, 4) palette as a
    .vox file, with a MATL chunk for each of `materials` (palette index 1..255 -> its string properties);
    returns how many models it holds.

    A box at most 256 a side is one model. A wider one is cut into models of at most 256 x 256 in x and z,
    placed by a scene graph (a root transform, a group, and a transform and a shape per model, on one
    layer) so that they come back together where they were, as MagicaVoxel shows them. The voxels are
    written as they are listed, a slab at a time, into a file beside `path` that then takes its place."""
    voxels = np.asarray(voxels)
    palette = np.asarray(palette)
    if voxels.ndim != 3 or voxels.dtype != np.uint8:
        raise ValueError(f"voxels must be a 3-D uint8 array, got {voxels.dtype} {voxels.shape}")
    if not (0 < voxels.shape[1] <= MAX_SIDE and voxels.shape[0] > 0 and voxels.shape[2] > 0):
        raise ValueError(f"each side must be at least 1, and y at most {MAX_SIDE}, got {voxels.shape}")
    if palette.shape != (256, 4):
        raise ValueError(f"palette must be (256, 4) RGBA, got {palette.shape}")
    pieces = [
        ((x, z), voxels[x : x + MAX_SIDE, :, z : z + MAX_SIDE])
        for x in range(0, voxels.shape[0], MAX_SIDE)
        for z in range(0, voxels.shape[2], MAX_SIDE)
    ]
    counts = [int(np.count_nonzero(piece)) for _, piece in pieces]
    tail = _scene_graph([(x, z, piece.shape) for (x, z), piece in pieces]) if len(pieces) > 1 else b""
    tail += _chunk(b"RGBA", np.concatenate([palette[1:], np.zeros((1, 4), np.uint8)]).astype(np.uint8).tobytes())
    tail += b"".join(_chunk(b"MATL", struct.pack("<i", i) + _dict(p)) for i, p in sorted((materials or {}).items()))
    models = sum(_SIZE_BYTES + _CHUNK_HEADER + 4 + 4 * count for count in counts)
    path = Path(path)
    part = path.with_name(path.name + ".part")
    with open(part, "wb") as out:
        out.write(b"VOX " + struct.pack("<i", VERSION) + b"MAIN" + struct.pack("<ii", 0, models + len(tail)))
        for (_, piece), count in zip(pieces, counts):
            out.write(_chunk(b"SIZE", struct.pack("<3i", *_z_up(piece).shape)))
            out.write(b"XYZI" + struct.pack("<iii", 4 + 4 * count, 0, count))
            for x in range(0, piece.shape[0], _SLAB):
                out.write(_xyzi(piece[x : x + _SLAB], x))
        out.write(tail)
    part.replace(path)
    return len(pieces)


_CHUNK_HEADER = 12  # id, content size, children size
_SIZE_BYTES = _CHUNK_HEADER + 12
_SLAB = 16  # x layers of a model listed at once: its coordinates stay a few MiB


def _xyzi(slab: np.ndarray, x: int) -> bytes:
    """The XYZI records (x, y, z, index; file axes, z up) of a slab of a model starting at layer `x`."""
    file_order = _z_up(slab)
    coords = np.argwhere(file_order)
    records = np.column_stack([coords, file_order[tuple(coords.T)]])
    records[:, 0] += x
    return records.astype(np.uint8).tobytes()


def _scene_graph(pieces) -> bytes:
    """Nodes that put model k back where it was cut from (pieces: its lowest corner x and z in the box and
    its shape, ours): a transform's `_t` is the model's centre in file axes (z up), size // 2 from its
    lowest corner, as the reader takes it; our z in [z, z + sz) is file y in [-z - sz, -z)."""
    children = [2 + 2 * k for k in range(len(pieces))]
    nodes = _chunk(b"LAYR", struct.pack("<i", 0) + _dict({}) + struct.pack("<i", -1))
    nodes += _transform(0, 1, -1, {})
    nodes += _chunk(
        b"nGRP", struct.pack("<i", 1) + _dict({}) + struct.pack(f"<{1 + len(children)}i", len(children), *children)
    )
    for k, (x, z, (sx, sy, sz)) in enumerate(pieces):
        centre = (x + sx // 2, -z - sz + sz // 2, sy // 2)
        nodes += _transform(children[k], children[k] + 1, 0, {"_t": " ".join(map(str, centre))})
        nodes += _chunk(b"nSHP", struct.pack("<i", children[k] + 1) + _dict({}) + struct.pack("<2i", 1, k) + _dict({}))
    return nodes


def _transform(node: int, child: int, layer: int, frame: dict) -> bytes:
    """An nTRN chunk of one frame: its node id, no attributes, its child, its layer."""
    return _chunk(b"nTRN", struct.pack("<i", node) + _dict({}) + struct.pack("<4i", child, -1, layer, 1) + _dict(frame))


def _dict(values: dict) -> bytes:
    """A DICT of the format: its count, then each key and value as a STRING."""
    out = struct.pack("<i", len(values))
    for key, value in values.items():
        for text in (str(key).encode(), str(value).encode()):
            out += struct.pack("<i", len(text)) + text
    return out


def _chunk(cid: bytes, content: bytes, children: bytes = b"") -> bytes:
    return cid + struct.pack("<ii", len(content), len(children)) + content + children
