import numpy as np
import pytest

from voxedit import blocks
from voxedit.blocks import EMISSION, OPAQUE, block_id, get_block


def test_required_blocks_have_their_properties():
    assert block_id("air") == 0
    expected = {
        "stone": (True, 0),
        "dirt": (True, 0),
        "grass": (True, 0),
        "sand": (True, 0),
        "snow": (True, 0),
        "water": (False, 0),
        "wood": (True, 0),
        "leaves": (False, 0),
        "torch": (False, 14),
        "glowstone": (True, 15),
    }
    for name, (opaque, emission) in expected.items():
        block = get_block(name)
        assert block.name == name
        assert (block.opaque, block.emission) == (opaque, emission)
        assert OPAQUE[block.id] == opaque and EMISSION[block.id] == emission
        assert get_block(block.id) is block
        assert len(block.color) == 3


def test_ids_are_distinct():
    ids = [b.id for b in blocks.all_blocks()]
    assert ids == list(range(len(ids)))


@pytest.mark.parametrize("key", ["obsidian", "", -1, 999, 2.0, None, True])
def test_unknown_block_raises(key):
    with pytest.raises(ValueError):
        get_block(key)


def test_unknown_name_raises():
    with pytest.raises(ValueError, match="obsidian"):
        block_id("obsidian")


def test_numpy_ids_accepted():
    assert get_block(np.uint8(1)).name == "stone"
