"""MagicaVoxel .vox: round trips, hand-made files for each chunk type, and real MagicaVoxel files."""

import struct
import time
import tracemalloc
import zlib
from pathlib import Path

import numpy as np
import pytest

from voxedit.vox import VoxFormatError, default_palette, read_vox, write_vox

SHARED_VOX = Path(__file__).resolve().parents[3] / "shared" / "data" / "vox"


def chunk(cid: bytes, content: bytes = b"", children: bytes = b"") -> bytes:
    return cid + struct.pack("<ii", len(content), len(children)) + content + children


def string(text: str) -> bytes:
    return struct.pack("<i", len(text)) + text.encode()


def dictionary(items: dict) -> bytes:
    return struct.pack("<i", len(items)) + b"".join(string(k) + string(v) for k, v in items.items())


def vox_file(*children: bytes) -> bytes:
    return b"VOX " + struct.pack("<i", 150) + chunk(b"MAIN", b"", b"".join(children))


def model(size, voxels) -> bytes:
    xyzi = b"".join(struct.pack("<4B", *v) for v in voxels)
    return chunk(b"SIZE", struct.pack("<3i", *size)) + chunk(b"XYZI", struct.pack("<i", len(voxels)) + xyzi)


def transform(node: int, child: int, frame: dict | None = None, layer: int = -1) -> bytes:
    body = struct.pack("<i", node) + dictionary({}) + struct.pack("<4i", child, -1, layer, 1) + dictionary(frame or {})
    return chunk(b"nTRN", body)


def group(node: int, children: list[int]) -> bytes:
    members = struct.pack(f"<{len(children) + 1}i", len(children), *children)
    return chunk(b"nGRP", struct.pack("<i", node) + dictionary({}) + members)


def shape(node: int, model_id: int = 0) -> bytes:
    return chunk(b"nSHP", struct.pack("<i", node) + dictionary({}) + struct.pack("<ii", 1, model_id) + dictionary({}))


def read(tmp_path, data: bytes):
    (tmp_path / "m.vox").write_bytes(data)
    return read_vox(tmp_path / "m.vox")


def chain(length: int) -> bytes:
    """A scene graph `length` nodes deep: transform, group, transform, ..., then a shape."""
    nodes = [transform(n, n + 1) if n % 2 == 0 else group(n, [n + 1]) for n in range(length - 1)]
    return b"".join(nodes) + shape(length - 1)


@pytest.mark.parametrize(
    "nodes",
    [
        transform(0, 0),  # a transform whose child is itself
        transform(0, 1) + group(1, [2]) + transform(2, 1),  # transform -> group -> transform -> the same group
        transform(0, 1) + group(1, [1]),  # a group containing itself
        transform(0, 1) + group(1, [2, 3]) + shape(2) + transform(3, 0),  # a loop back to the root
        chain(65),
    ],
    ids=["transform-is-its-own-child", "transform-group-loop", "group-contains-itself", "loop-to-root", "deep-65"],
)
def test_scene_graph_cycles_and_depth_past_64_are_refused(tmp_path, nodes):
    with pytest.raises(VoxFormatError, match="contains itself|deeper than 64"):
        read(tmp_path, vox_file(model((1, 1, 1), [(0, 0, 0, 1)]), nodes))


def test_a_scene_graph_64_deep_and_a_shared_shape_are_read(tmp_path):
    assert len(read(tmp_path, vox_file(model((1, 1, 1), [(0, 0, 0, 1)]), chain(64)))) == 1
    shared = transform(0, 1) + group(1, [2, 2, 3]) + transform(2, 4) + transform(3, 4, {"_t": "5 0 0"}) + shape(4)
    models = read(tmp_path, vox_file(model((1, 1, 1), [(0, 0, 0, 1)]), shared))  # a DAG, not a cycle
    assert sorted(m.position for m in models) == [(0, 0, -1), (0, 0, -1), (5, 0, -1)]  # file y [0, 1): our z [-1, 0)


def amplified(kind: str) -> bytes:
    one = model((1, 1, 1), [(0, 0, 0, 1)])
    if kind == "200-instances-of-256^3":  # the 960-byte file of the issue: a group of 200 children, one shape
        big = model((256, 256, 256), [(0, 0, 0, 1)])
        return vox_file(big, transform(0, 1), group(1, [2] * 200), transform(2, 3), shape(3))
    if kind == "17-models-of-256^3":
        return vox_file(*[model((256, 256, 256), []) for _ in range(17)])
    if kind == "100,000-instances":  # past MAX_INSTANCES: refused as the walk finds them
        return vox_file(one, transform(0, 1), group(1, [2] * 100_000), transform(2, 3), shape(3))
    if kind == "a-solid-teardown-model":  # 5 M voxels in 5 KB, past MAX_VOXELS: refused once inflated
        size = struct.pack("<3i", 256, 256, 80)
        return vox_file(chunk(b"SIZE", size), chunk(b"TDCZ", size + zlib.compress(bytes([1]) * (256 * 256 * 80), 9)))
    # a million visits of a node that is not there: 1000 groups of 1000
    return vox_file(one, transform(0, 1), group(1, [2] * 1000), group(2, [9] * 1000))


@pytest.mark.parametrize(
    "kind",
    ["200-instances-of-256^3", "17-models-of-256^3", "100,000-instances", "a-solid-teardown-model", "a-million-steps"],
)
def test_a_small_file_that_asks_for_too_much_is_refused_before_anything_is_made(tmp_path, kind):
    data = amplified(kind)
    assert len(data) < (1_000_000 if kind == "100,000-instances" else 10_000)
    tracemalloc.start()  # numpy reports its arrays to it: the peak is what the reader asked for
    started = time.perf_counter()
    try:
        with pytest.raises(VoxFormatError, match="past|more than"):
            read(tmp_path, data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - started < 2
    assert peak < 64 * 2**20  # one 256³ model is 16 MiB; 17 of them made 16 (256 MiB) before the bound was met


@pytest.mark.parametrize(
    "frame",
    [
        {"_r": "abc"},
        {"_r": "5"},  # rows 1 and 2 both name axis 1: it squashed a solid 4^3 model to 4 voxels
        {"_r": "200"},
        {"_r": "-1"},
        {"_r": "1" * 5000},
        {"_t": "1 2"},
        {"_t": f"{2**70} 0 0"},
        {"_t": "1 2 x"},
    ],
    ids=lambda frame: "{}={:.12}".format(*next(iter(frame.items()))),
)
def test_a_bad_transform_frame_is_a_vox_format_error_naming_its_chunk(tmp_path, frame):
    data = vox_file(model((2, 2, 2), [(0, 0, 0, 1)]), transform(0, 1, frame), shape(1))
    with pytest.raises(VoxFormatError, match="the nTRN chunk at byte 64"):
        read(tmp_path, data)


def test_every_rotation_byte_keeps_a_solid_model_whole_or_is_refused(tmp_path):
    solid = model((4, 3, 2), [(x, y, z, 9) for x in range(4) for y in range(3) for z in range(2)])
    rotations = 0
    for bits in range(128):
        data = vox_file(solid, transform(0, 1, {"_r": str(bits)}), shape(1))
        try:
            [turned] = read(tmp_path, data)
        except VoxFormatError:
            continue
        rotations += 1
        assert sorted(turned.voxels.shape) == [2, 3, 4] and (turned.voxels == 9).all(), bits
    assert rotations == 48  # 6 orders of the axes x 8 signs


def tdcz(size, cells: np.ndarray, cut: int = 0) -> bytes:
    """A TDCZ chunk as Teardown-Converter writes it: 8 KiB at a time, sync-flushed, with no final block
    (and, for a damaged one, `cut` bytes short)."""
    compressor, raw = zlib.compressobj(9), cells.transpose(2, 1, 0).tobytes()  # x fastest, then y, then z
    stream = b"".join(
        compressor.compress(raw[i : i + 8192]) + compressor.flush(zlib.Z_SYNC_FLUSH) for i in range(0, len(raw), 8192)
    )
    return chunk(b"TDCZ", struct.pack("<3i", *size) + stream[: len(stream) - cut])


def test_teardown_tdcz_models_read_like_xyzi_ones(tmp_path):
    rng = np.random.default_rng(3)
    cells = (rng.random((5, 3, 4)) < 0.4).astype(np.uint8) * rng.integers(1, 256, (5, 3, 4)).astype(np.uint8)
    size = chunk(b"SIZE", struct.pack("<3i", 5, 3, 4))
    xyzi = model((5, 3, 4), [(*map(int, at), int(cells[tuple(at)])) for at in np.argwhere(cells)])
    [(expected, _)] = read(tmp_path, vox_file(xyzi))
    [(voxels, _)] = read(tmp_path, vox_file(size + tdcz((5, 3, 4), cells)))
    np.testing.assert_array_equal(voxels, expected)
    for bad in (size + tdcz((5, 3, 3), cells[:, :, :3]), size + tdcz((5, 3, 4), cells, cut=20), tdcz((5, 3, 4), cells)):
        with pytest.raises(VoxFormatError, match="TDCZ"):
            read(tmp_path, vox_file(bad))


def test_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    voxels = (rng.random((7, 5, 9)) < 0.3).astype(np.uint8) * rng.integers(1, 256, (7, 5, 9)).astype(np.uint8)
    palette = rng.integers(0, 256, (256, 4)).astype(np.uint8)
    palette[0] = 0
    write_vox(tmp_path / "m.vox", voxels, palette)
    [(back, back_palette)] = read_vox(tmp_path / "m.vox")
    np.testing.assert_array_equal(back, voxels)
    np.testing.assert_array_equal(back_palette[1:], palette[1:])


def test_write_checks_its_input(tmp_path):
    with pytest.raises(ValueError):
        write_vox(tmp_path / "x.vox", np.zeros((2, 257, 2), np.uint8), default_palette())  # y: the file's height
    with pytest.raises(ValueError):
        write_vox(tmp_path / "x.vox", np.zeros((2, 2, 2), np.uint8), np.zeros((255, 4), np.uint8))


def test_a_files_x_y_z_is_our_x_z_minus_y_and_rgba_entry_i_is_index_i_plus_1(tmp_path):
    rgba = bytes([10, 20, 30, 255]) + bytes(4 * 255)
    data = vox_file(model((2, 3, 4), [(1, 2, 3, 1)]), chunk(b"RGBA", rgba))
    (tmp_path / "a.vox").write_bytes(data)
    [(voxels, palette)] = read_vox(tmp_path / "a.vox")
    assert voxels.shape == (2, 4, 3) and voxels[1, 3, 0] == 1  # file y = 2 of 0..2 is the lowest z
    assert tuple(palette[1]) == (10, 20, 30, 255)


def test_a_model_comes_in_turned_never_mirrored(tmp_path):
    """Swapping y and z alone would mirror every model (a left hand becomes a right one)."""
    cells = [(0, 0, 0, 1), (1, 0, 0, 2), (0, 1, 0, 3), (0, 0, 1, 4)]  # the origin and one step along x, y, z
    (tmp_path / "axes.vox").write_bytes(vox_file(model((2, 2, 2), cells)))
    [(voxels, _)] = read_vox(tmp_path / "axes.vox")
    where = {int(voxels[c]): np.array(c) for c in zip(*np.nonzero(voxels))}
    x, y, z = (where[i] - where[1] for i in (2, 3, 4))
    assert (x.tolist(), y.tolist(), z.tolist()) == ([1, 0, 0], [0, 0, -1], [0, 1, 0])  # the file's up is our y
    assert np.cross(x, y).tolist() == z.tolist()  # still right-handed: a turn


def test_no_rgba_chunk_means_the_default_palette(tmp_path):
    (tmp_path / "a.vox").write_bytes(vox_file(model((1, 1, 1), [(0, 0, 0, 1)])))
    [(_, palette)] = read_vox(tmp_path / "a.vox")
    assert tuple(palette[1]) == (255, 255, 255, 255) and tuple(palette[255]) == (0x11, 0x11, 0x11, 255)


def hand_made_scene() -> bytes:
    """Two models placed by a scene graph (a translation, a quarter turn), a hidden layer, a material."""
    identity = {}
    turn = {"_r": str(1 | (0 << 2) | (1 << 4)), "_t": "0 0 0"}  # x <- y, y <- -x: a quarter turn about z
    nodes = (
        chunk(b"nTRN", struct.pack("<i", 0) + dictionary({}) + struct.pack("<4i", 1, -1, -1, 1) + dictionary({}))
        + chunk(b"nGRP", struct.pack("<i", 1) + dictionary({}) + struct.pack("<4i", 3, 2, 4, 6))
        + chunk(
            b"nTRN",
            struct.pack("<i", 2)
            + dictionary({"_name": "moved"})
            + struct.pack("<4i", 3, -1, 0, 1)
            + dictionary({"_t": "10 20 30"}),
        )
        + chunk(b"nSHP", struct.pack("<i", 3) + dictionary({}) + struct.pack("<ii", 1, 0) + dictionary({}))
        + chunk(b"nTRN", struct.pack("<i", 4) + dictionary({}) + struct.pack("<4i", 5, -1, 1, 1) + dictionary(turn))
        + chunk(b"nSHP", struct.pack("<i", 5) + dictionary({}) + struct.pack("<ii", 1, 1) + dictionary(identity))
        + chunk(b"nTRN", struct.pack("<i", 6) + dictionary({}) + struct.pack("<4i", 7, -1, 2, 1) + dictionary({}))
        + chunk(b"nSHP", struct.pack("<i", 7) + dictionary({}) + struct.pack("<ii", 1, 0) + dictionary({}))
        + chunk(b"LAYR", struct.pack("<i", 2) + dictionary({"_hidden": "1"}) + struct.pack("<i", -1))
        + chunk(b"MATL", struct.pack("<i", 1) + dictionary({"_type": "_metal"}))
        + chunk(b"rOBJ", dictionary({"_type": "_bg"}))  # unknown to the reader: skipped
    )
    return vox_file(model((2, 2, 2), [(0, 0, 0, 5)]), model((3, 1, 1), [(0, 0, 0, 7), (2, 0, 0, 8)]), nodes)


@pytest.mark.parametrize("rotation, cells", [("4", (-1, 0)), ("20", (0, -1))])  # as is; x flipped
def test_a_flipped_node_covers_the_cells_magicavoxel_gives_it(tmp_path, rotation, cells):
    """MagicaVoxel turns each cell's centre: cell v lands at floor(R (v + 0.5 - size // 2)) + t, so a
    mirrored copy of an even-sized model covers the same cells as the model, not one cell over."""
    nodes = transform(0, 1) + group(1, [2]) + transform(2, 3, {"_r": rotation}) + shape(3)
    [placed] = read(tmp_path, vox_file(model((2, 1, 1), [(0, 0, 0, 1), (1, 0, 0, 2)]), nodes))
    x_of = {int(placed.voxels[x, 0, 0]): placed.position[0] + x for x in range(2)}
    assert (x_of[1], x_of[2]) == cells


def test_scene_graph_places_models_and_hides_hidden_layers(tmp_path):
    data = hand_made_scene()
    (tmp_path / "s.vox").write_bytes(data)
    models = read_vox(tmp_path / "s.vox")
    assert len(models) == 2  # the third shape sits on a hidden layer
    moved, turned = models
    # anchored at the box centre: file lo (9, 19, 29), so our z spans file y [19, 21) turned to [-21, -19)
    assert moved.name == "moved" and moved.position == (10 - 1, 30 - 1, -(20 - 1 + 2))
    assert moved.voxels[0, 0, 1] == 5
    assert turned.voxels.shape == (1, 1, 3)  # the 3-long model now runs along the file's y (our z)
    assert sorted(turned.voxels.reshape(-1).tolist()) == [0, 7, 8]


@pytest.mark.parametrize("data", [b"", b"VOX", b"RIFF" + bytes(20), vox_file(chunk(b"SIZE", b"\x01"))])
def test_damaged_files_raise(tmp_path, data):
    (tmp_path / "bad.vox").write_bytes(data)
    with pytest.raises(VoxFormatError):
        read_vox(tmp_path / "bad.vox")


def test_truncated_real_file_raises(tmp_path):
    data = (
        (SHARED_VOX / "chr_knight.vox").read_bytes()
        if SHARED_VOX.is_dir()
        else vox_file(model((4, 4, 4), [(1, 1, 1, 1)] * 40))
    )
    (tmp_path / "cut.vox").write_bytes(data[: len(data) // 2])
    with pytest.raises(VoxFormatError, match=r"the MAIN chunk at byte 8 .* cut short") as raised:
        read_vox(tmp_path / "cut.vox")
    assert "cut.vox" in str(raised.value) and f"at byte {len(data) // 2}" in str(raised.value)


needs_shared = pytest.mark.skipif(not SHARED_VOX.is_dir(), reason=f"{SHARED_VOX} (shared/data/vox) is absent")


@needs_shared
def test_real_knight_reads_to_one_model_with_its_voxels_and_colours():
    [(voxels, palette)] = read_vox(SHARED_VOX / "chr_knight.vox")
    assert voxels.shape == (20, 20, 21)  # SIZE 20 x 21 x 20, z up -> y up
    assert int((voxels > 0).sum()) == 398
    used = np.unique(voxels[voxels > 0])
    assert (palette[used, 3] == 255).all()  # every colour it uses is opaque
    assert len(used) > 5


@needs_shared
def test_real_scene_places_many_models_on_visible_layers():
    models = read_vox(SHARED_VOX / "test_multiple_model_scene.vox")
    assert len(models) == 104
    assert sum(int((m.voxels > 0).sum()) for m in models) == 12926
    positions = {m.position for m in models}
    assert len(positions) > 50  # placed apart by their transforms, not stacked at the origin
    assert all(m.palette.shape == (256, 4) for m in models)


def test_pack_and_matt_chunks_of_the_old_format_are_read_past(tmp_path):
    matt = struct.pack("<iifi", 1, 1, 0.5, 0)  # material 1: metal, weight 0.5, no properties
    data = vox_file(
        chunk(b"PACK", struct.pack("<i", 2)),
        model((1, 1, 1), [(0, 0, 0, 3)]),
        model((2, 1, 1), [(1, 0, 0, 4)]),
        chunk(b"MATT", matt),
    )
    (tmp_path / "old.vox").write_bytes(data)
    models = read_vox(tmp_path / "old.vox")
    assert [m.voxels.shape for m in models] == [(1, 1, 1), (2, 1, 1)]
    assert models[1].voxels[1, 0, 0] == 4


def test_exported_box_round_trips_through_vox(tmp_path):
    from voxedit.storage import export_vox, import_vox
    from voxedit.world import World

    world = World()
    world.set_region((2, 40, 2), np.random.default_rng(5).integers(0, 8, (6, 5, 4)).astype(np.uint8))
    export_vox(world, tmp_path / "box.vox", (2, 40, 2), (8, 45, 6))
    back = World()
    import_vox(back, tmp_path / "box.vox", (2, 40, 2), colours="nearest")  # each colour to its block again
    np.testing.assert_array_equal(back.get_region((2, 40, 2), (8, 45, 6)), world.get_region((2, 40, 2), (8, 45, 6)))


def fuzz_input(name: str, tmp_path) -> bytes:
    if name == "rgb":  # a small file as write_vox makes it: SIZE, XYZI, RGBA
        write_vox(tmp_path / "rgb.vox", np.arange(60, dtype=np.uint8).reshape(5, 3, 4), default_palette())
        return (tmp_path / "rgb.vox").read_bytes()
    if name == "tdcz":
        cells = (np.random.default_rng(8).random((6, 5, 4)) < 0.5).astype(np.uint8) * 3
        return vox_file(chunk(b"SIZE", struct.pack("<3i", 6, 5, 4)), tdcz((6, 5, 4), cells), chain(6))
    if name == "scene":
        return hand_made_scene()
    if not SHARED_VOX.is_dir():
        pytest.skip(f"{SHARED_VOX} (shared/data/vox) is absent")
    return (SHARED_VOX / f"{name}.vox").read_bytes()


@pytest.mark.parametrize("name", ["rgb", "tdcz", "scene", "chr_knight", "test_multiple_model_scene"])
def test_random_damage_raises_nothing_but_vox_format_errors_and_never_takes_long(tmp_path, name):
    data = fuzz_input(name, tmp_path)
    rng = np.random.default_rng(len(data))
    for trial in range(250):
        damaged = bytearray(data)
        for at in rng.integers(8, len(data), int(rng.integers(1, 4))):
            damaged[at] = int(rng.integers(256)) if rng.random() < 0.7 else damaged[at] ^ 1 << int(rng.integers(8))
        if rng.random() < 0.2:
            damaged = damaged[: int(rng.integers(len(damaged)))]
        started = time.perf_counter()
        try:
            read(tmp_path, bytes(damaged))
        except VoxFormatError:
            pass
        assert time.perf_counter() - started < 2, f"trial {trial}"
