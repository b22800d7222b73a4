"""Images for Jupyter and for files, through the engine's writers."""

import pickle
import struct

import numpy as np
import pytest

import lambert
from conftest import HEIGHT, WIDTH, two_quads

PNG = b"\x89PNG\r\n\x1a\n"
EXR = b"\x76\x2f\x31\x01"


def png_size(data):
    assert data[:8] == PNG
    return struct.unpack(">II", data[16:24])


def test_repr_png_is_the_colour_as_png():
    r = lambert.render(two_quads(), width=20, height=10, aovs=["depth"])
    data = r._repr_png_()
    assert isinstance(data, bytes) and png_size(data) == (20, 10)


def test_save_png_writes_aovs_beside_it(tmp_path):
    r = lambert.render(two_quads(), width=20, height=10, aovs=["depth", "object_id"])
    written = r.save(tmp_path / "out.png")
    names = sorted(p.name for p in map(__import__("pathlib").Path, written))
    assert names == ["out.depth.exr", "out.object_id.exr", "out.png"]
    assert png_size((tmp_path / "out.png").read_bytes()) == (20, 10)
    assert (tmp_path / "out.depth.exr").read_bytes()[:4] == EXR


def test_save_exr(tmp_path):
    r = lambert.render(two_quads(), width=20, height=10)
    r.save(str(tmp_path / "out.exr"))
    assert (tmp_path / "out.exr").read_bytes()[:4] == EXR


def test_save_errors(tmp_path):
    r = lambert.render(two_quads(), width=4, height=4)
    with pytest.raises(ValueError, match="out.bmp"):
        r.save(tmp_path / "out.bmp")
    with pytest.raises(OSError):
        r.save(tmp_path / "no" / "such" / "folder.png")


def test_arrays_are_the_films_buffers_handed_over(tmp_path):
    r = lambert.render(two_quads(), width=WIDTH, height=HEIGHT, aovs=["depth", "normal_world", "object_id"])
    c = r.color
    # One array per output, every time, wrapping the buffer the engine rendered into (numpy
    # holds the Rust Vec: no copy was made).
    assert c is r.color and r.depth is r.depth and r.aov("object_id") is r.object_id
    for a in (c, r.depth, r.normals, r.object_id):
        assert type(a.base.base).__name__ == "PySliceContainer", type(a.base.base)
    # The arrays are the result's storage: what is changed in them is what it saves.
    before = r.color_u8.copy()
    c[:] = 0.0
    r.object_id[0, 0] = 7
    assert r.color_u8.max() == 0 and before.max() > 0
    again = pickle.loads(pickle.dumps(r))
    assert again.color.max() == 0 and again.object_id[0, 0] == 7
    r.save(tmp_path / "zero.png")
    assert pickle.loads(pickle.dumps(r)).color.tobytes() == c.tobytes()


def test_an_engine_panic_is_a_runtime_error():
    # (An engine bug: the hook panics inside the engine's guard, as a failed assertion would.)
    with pytest.raises(RuntimeError, match="internal error in the Lambert engine.*test panic"):
        lambert._lambert._panic("test panic")
    try:
        lambert._lambert._panic("caught")
    except Exception as e:  # noqa: BLE001 - the point: `except Exception` catches it
        assert isinstance(e, RuntimeError)
