"""Rendering on Ray (a local Ray of two CPUs on 127.0.0.1): tiles and frames rendered by
Ray workers equal the local render bit for bit, every output; a worker killed mid-render,
or a task that fails, still gives the complete, equal image."""

import pathlib
import pickle

import numpy as np
import pytest

import lambert

ray = pytest.importorskip("ray", reason="Ray is not installed (pip install 'ray>=2.9')")
import lambert.distributed as dist  # noqa: E402  (needs Ray only when called)

SHOWCASE = pathlib.Path(__file__).resolve().parents[3] / "scenes" / "showcase.toml"
AOVS = ["depth", "z_eye", "distance", "normal_world", "albedo", "object_id", "material_id", "primitive_id"]


@pytest.fixture(scope="module", autouse=True)
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, _node_ip_address="127.0.0.1")
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def showcase():
    return lambert.load(SHOWCASE)


def assert_same(a, b, what):
    """Colour and every AOV of ``a`` and ``b`` hold the same bits."""
    assert (a.width, a.height, a.aovs) == (b.width, b.height, b.aovs), what
    assert a.color.tobytes() == b.color.tobytes(), f"{what}: colour"
    for name in a.aovs:
        assert a.aov(name).tobytes() == b.aov(name).tobytes(), f"{what}: {name}"


# Textures, shadow maps, an environment behind everything; jittered samples seeded per pixel.
SETTINGS = dict(width=150, height=100, spp=4, sample_pattern="stratified", seed=3, aovs=AOVS)


@pytest.mark.parametrize("renderer", ["raster", "raytrace"])
def test_tiles_equal_the_local_render(showcase, renderer):
    local = lambert.render(showcase, renderer=renderer, **SETTINGS)
    tiled = dist.render(showcase, tiles=(3, 2), renderer=renderer, **SETTINGS)
    assert_same(local, tiled, f"{renderer}, 3×2 tiles")
    assert dist.last_run["pieces"] == 6
    # Each worker process unpickled the scene once, not once per tile.
    assert dist.last_run["scene_loads"] == dist.last_run["workers"] <= 2
    # Uneven tiles (not on the 64-pixel grid) too.
    odd = dist.render(showcase, tiles=(7, 5), renderer=renderer, **SETTINGS)
    assert_same(local, odd, f"{renderer}, 7×5 tiles")
    assert np.isfinite(local.color).all() and local.color.max() > 0.1


def test_frames_equal_local_renders(showcase):
    base = showcase.cameras[0]
    eye = np.array(base.eye)
    cams = []
    for angle in (0.0, 0.4, 0.8):
        c, s = np.cos(angle), np.sin(angle)
        e = [c * eye[0] + s * eye[2], eye[1], -s * eye[0] + c * eye[2]]
        cams.append(lambert.Camera(eye=e, look_at=[0, 0.4, 0], fov_deg=40))
    frames = dist.render_frames(showcase, cams, renderer="raytrace", **SETTINGS)
    assert len(frames) == 3
    for i, (cam, frame) in enumerate(zip(cams, frames)):
        assert_same(lambert.render(showcase, cam, renderer="raytrace", **SETTINGS), frame, f"frame {i}")
    assert frames[0].color.tobytes() != frames[1].color.tobytes(), "the frames differ"
    assert dist.render_frames(showcase, []) == []


@pytest.mark.parametrize("mode", ["exit"])
def test_a_killed_worker_still_gives_the_whole_image(showcase, tmp_path, mode):
    local = lambert.render(showcase, **SETTINGS)
    marker = tmp_path / "died"
    result = dist.render(showcase, tiles=(2, 2), _fault={"piece": 2, "marker": str(marker), "mode": mode},
                         **SETTINGS)
    assert marker.exists(), "the fault was injected"
    assert_same(local, result, "after a killed worker")


def test_engine_errors_are_raised_on_the_driver_and_not_retried(showcase, tmp_path):
    with pytest.raises(ValueError, match="did you mean 'width'"):
        dist.render(showcase, widht=10)
    with pytest.raises(ValueError, match="invalid tiles"):
        dist.render(showcase, tiles=(0, 2), width=10, height=10)
    with pytest.raises(ValueError, match="invalid tiles"):
        dist.render(showcase, tiles=(11, 2), width=10, height=10)
    with pytest.raises(ValueError, match="camera"):
        dist.render_frames(showcase, [7], width=10, height=10)
    # An exception in a task reaches the driver once (retry_exceptions is off).
    marker = tmp_path / "raised"
    with pytest.raises(RuntimeError, match="injected failure"):
        dist.render(showcase, tiles=(2, 1), width=32, height=16,
                    _fault={"piece": 1, "marker": str(marker), "mode": "raise"})


def test_scenes_and_results_pickle_to_equal_renders(showcase):
    again = pickle.loads(pickle.dumps(showcase))
    small = dict(SETTINGS, width=48, height=32)
    r = lambert.render(showcase, **small)
    assert_same(r, lambert.render(again, **small), "the unpickled scene")
    assert_same(r, pickle.loads(pickle.dumps(r)), "the unpickled result")
    assert again.render_settings() == showcase.render_settings()
    with pytest.raises(ValueError, match="not a pickled lambert.Scene"):
        lambert.Scene._from_bytes(b"LMBR\x05" + b"0.1.0" + b"\x00")
    with pytest.raises(ValueError, match="pickled by Lambert 9.9.9"):
        lambert.Scene._from_bytes(b"LMBS\x05" + b"9.9.9" + b"\x00")
    with pytest.raises(ValueError, match="not a pickled"):
        lambert.Scene._from_bytes(pickle.dumps(showcase)[:40])


def test_the_lambert_ray_command_writes_the_local_image(tmp_path):
    import subprocess
    import sys

    from lambert import ray_cli

    out = tmp_path / "tiled.png"
    argv = [str(SHOWCASE), "-o", str(out), "--tiles", "3x2", "--width", "96", "--height", "64", "--set", "spp=4",
            "--set", "sample_pattern=stratified", "--renderer", "raytrace", "-q"]
    assert ray_cli.main(argv) == 0
    local = tmp_path / "local.png"
    lambert.render(lambert.load(SHOWCASE), width=96, height=64, spp=4, sample_pattern="stratified",
                   renderer="raytrace").save(local)
    assert out.read_bytes() == local.read_bytes()
    assert ray_cli.main([str(SHOWCASE), "-o", str(tmp_path / "x.png"), "--set", "widht=3", "-q"]) == 1
    assert not (tmp_path / "x.png").exists()
    # No output over an input: the showcase's own texture is refused, untouched, before rendering.
    texture = SHOWCASE.parent / "assets/meshes/spot/spot_texture.png"
    before = texture.read_bytes()
    assert ray_cli.main([str(SHOWCASE), "-o", str(texture), "--width", "16", "--height", "12", "-q"]) == 1
    assert texture.read_bytes() == before
    with pytest.raises(ValueError, match="would overwrite the input file"):
        lambert.load(SHOWCASE).check_output(texture)
    with pytest.raises(ValueError, match="would overwrite the input file"):
        lambert.load(SHOWCASE).check_output(tmp_path / "x.png", aovs=["depth"]) or \
            lambert.load(SHOWCASE).check_output(texture, aovs=["depth"])
    # The console script is installed with the package.
    script = pathlib.Path(sys.executable).with_name("lambert-ray")
    assert script.exists(), script
    help_text = subprocess.run([str(script), "--help"], capture_output=True, text=True, check=True).stdout
    assert "--address" in help_text and "--tiles" in help_text
