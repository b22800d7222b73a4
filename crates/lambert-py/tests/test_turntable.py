"""lambert.turntable: the orbit's frames (count, size, frame 0 as a direct render, the scene
in view all the way round) and the files it writes through imageio, when installed."""

import math
import sys

import numpy as np
import pytest

import lambert
from lambert.turntable import _cameras

W, H = 32, 24


def box_scene():
    """A box longer along x than along z, so its views change as the camera goes round,
    under a directional light."""
    return lambert.Scene.from_dict({
        "light": [{"type": "directional", "direction": [-1, -1, -1]}, {"type": "ambient", "intensity": 0.2}],
        "object": [{"shape": "box", "min": [0.5, -0.5, -0.7], "max": [3.5, 0.5, -0.1]}],
    })


def test_frame_count_and_shape():
    views = lambert.turntable(box_scene(), frames=5, width=W, height=H)
    assert len(views) == 5
    for v in views:
        assert v.shape == (H, W, 3) and v.dtype == np.uint8


def test_frame_0_is_a_direct_render_through_the_same_camera():
    s = box_scene()
    views = lambert.turntable(s, frames=4, width=W, height=H, renderer="raytrace")
    cam = _cameras(s, 4, 20.0, None, None, 40.0, (0, 1, 0), W / H)[0]
    direct = lambert.render(s, camera=cam, width=W, height=H, renderer="raytrace").color_u8
    assert np.array_equal(views[0], direct)


def test_the_default_orbit_follows_the_documented_formula():
    s = box_scene()
    lo, hi = (np.array(b, dtype=np.float64) for b in s.bounds)
    c = (lo + hi) / 2
    r = 1.1 * np.linalg.norm(hi - lo) / 2
    half = min(math.radians(20), math.atan(W / H * math.tan(math.radians(20))))
    d = r / math.sin(half)
    for i, cam in enumerate(_cameras(s, 8, 20.0, None, None, 40.0, (0, 1, 0), W / H)):
        az, el = 2 * math.pi * i / 8, math.radians(20)
        eye = c + d * np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
        np.testing.assert_allclose(cam.eye, eye, atol=1e-5 * d)
        np.testing.assert_allclose(cam.forward, (c - eye) / d, atol=1e-5)


def test_frames_differ_as_the_camera_moves():
    views = lambert.turntable(box_scene(), frames=4, width=W, height=H)
    for a in range(4):
        for b in range(a + 1, 4):
            assert (views[a] != views[b]).any(), (a, b)


def test_the_scene_stays_in_view_in_every_frame():
    # The object covers pixels in every frame and never touches the image border (the
    # framing sphere only touches it), by the object_id AOV through the same cameras.
    s = box_scene()
    views = lambert.turntable(s, frames=12, elevation=35, width=W, height=H, aovs=["object_id"])
    assert len(views) == 12
    for i, cam in enumerate(_cameras(s, 12, 35.0, None, None, 40.0, (0, 1, 0), W / H)):
        ids = lambert.render(s, camera=cam, width=W, height=H, aovs=["object_id"]).object_id
        seen = ids != lambert.NO_ID
        assert seen.sum() > 20, i
        border = np.concatenate([seen[0], seen[-1], seen[:, 0], seen[:, -1]])
        assert not border.any(), i


def test_a_z_up_orbit_keeps_the_scene_in_view():
    s = box_scene()
    views = lambert.turntable(s, frames=3, up=(0, 0, 1), width=W, height=H)
    background = views[0][0, 0]
    for v in views:
        assert (v != background).any(axis=2).sum() > 20


def test_the_aspect_comes_from_the_first_frame_when_not_given():
    # A tall image from the scene's [render] table: the horizontal field of view bounds it.
    s = lambert.Scene.from_dict({"render": {"width": 16, "height": 40},
                                 "light": [{"type": "ambient"}],
                                 "object": [{"shape": "box", "min": [0.5, -0.5, -0.7], "max": [3.5, 0.5, -0.1]}]})
    views = lambert.turntable(s, frames=2)
    assert views[0].shape == (40, 16, 3)
    cam = _cameras(s, 2, 20.0, None, None, 40.0, (0, 1, 0), 16 / 40)[0]
    assert np.array_equal(views[0], lambert.render(s, camera=cam).color_u8)
    ids = lambert.render(s, camera=cam, aovs=["object_id"]).object_id
    seen = ids != lambert.NO_ID
    assert seen.any() and not np.concatenate([seen[:, 0], seen[:, -1]]).any()


@pytest.mark.parametrize("bad", [{"frames": 0}, {"frames": 2.5}, {"elevation": 90}, {"fov": 0},
                                 {"up": (0, 0, 0)}, {"distance": -1}])
def test_bad_orbits_raise_value_error(bad):
    with pytest.raises(ValueError):
        lambert.turntable(box_scene(), **{"frames": 2, "width": 8, "height": 6, **bad})


def test_an_unknown_extension_raises_value_error_before_rendering(tmp_path):
    with pytest.raises(ValueError, match="expected one of .gif, .mp4"):
        lambert.turntable(box_scene(), tmp_path / "orbit.avi", frames=2, width=8, height=6)
    assert not (tmp_path / "orbit.avi").exists()


@pytest.mark.parametrize("missing, package", [("imageio.v3", "pip install imageio"), ("PIL", "pip install pillow")])
def test_a_missing_gif_writer_raises_import_error_naming_it(tmp_path, monkeypatch, missing, package):
    if missing == "PIL":
        pytest.importorskip("imageio.v3", reason="the pillow check comes after imageio's (pip install imageio)")
    monkeypatch.setitem(sys.modules, missing, None)  # (makes `import missing` raise ImportError)
    with pytest.raises(ImportError, match=package):
        lambert.turntable(box_scene(), tmp_path / "orbit.gif", frames=2, width=8, height=6)


def test_a_missing_mp4_writer_raises_import_error_naming_it(tmp_path, monkeypatch):
    pytest.importorskip("imageio.v3", reason="the MP4 writer check comes after imageio's (pip install imageio)")
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(ImportError, match="pip install imageio-ffmpeg"):
        lambert.turntable(box_scene(), tmp_path / "orbit.mp4", frames=2, width=8, height=6)


def test_a_gif_is_written_and_reads_back(tmp_path):
    iio = pytest.importorskip("imageio.v3", reason="writing a GIF needs imageio (pip install imageio pillow)")
    pytest.importorskip("PIL", reason="imageio writes GIFs through pillow (pip install pillow)")
    path = tmp_path / "orbit.gif"
    views = lambert.turntable(box_scene(), path, frames=4, fps=10, width=W, height=H)
    frames = iio.imread(path, index=None)
    assert frames.shape[:3] == (4, H, W)
    meta = iio.immeta(path, index=0)
    assert meta.get("loop") == 0 and meta.get("duration") == 100
    # GIF frames are palette-quantized: close to the rendered ones, not equal.
    assert np.abs(frames[..., :3].astype(int) - np.stack(views).astype(int)).mean() < 8


def test_an_mp4_is_written_and_reads_back(tmp_path):
    iio = pytest.importorskip("imageio.v3", reason="writing an MP4 needs imageio (pip install imageio imageio-ffmpeg)")
    pytest.importorskip("imageio_ffmpeg",
                        reason="imageio writes MP4s through imageio-ffmpeg (pip install imageio-ffmpeg)")
    path = tmp_path / "orbit.mp4"
    # (A size that is not a multiple of 16 is kept, not resized by imageio-ffmpeg.)
    lambert.turntable(box_scene(), path, frames=5, fps=10, width=40, height=30)
    frames = iio.imread(path, plugin="FFMPEG", index=None)
    assert frames.shape == (5, 30, 40, 3)
    assert iio.immeta(path, plugin="FFMPEG")["fps"] == 10
