"""Images for Jupyter and for files, through the engine's writers."""

import struct

import numpy as np
import pytest

import lambert
from conftest import two_quads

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
