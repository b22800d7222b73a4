"""Scenes from files, dicts and code, through the scene file's checks; errors naming the
file, line and field."""

import os
import pathlib

import numpy as np
import pytest

import lambert
from conftest import quad, two_quads

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENES = REPO / "scenes"


def test_load_a_scene_file_with_its_render_settings():
    s = lambert.load(SCENES / "shading_phong.toml")
    assert s.object_count > 0 and len(s.cameras) >= 1
    r = lambert.render(s, width=32, height=24)
    assert r.color.shape == (24, 32, 3) and r.color.max() > 0


@pytest.mark.parametrize("ext", ["obj", "ply", "gltf"])
def test_load_model_files_framed_automatically(tmp_path, ext):
    # A model file of each format, written here, framed with a camera and lights on load.
    if ext == "obj":
        (tmp_path / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    elif ext == "ply":
        (tmp_path / "m.ply").write_text(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
        )
    else:
        s = lambert.load(SCENES / "assets/gltf/orientation-test/glTF-Embedded/OrientationTest.gltf")
        assert s.object_count > 1 and len(s.cameras) >= 1
        return
    s = lambert.load(tmp_path / f"m.{ext}")
    assert s.object_count == 1 and s.triangle_count == 1 and len(s.cameras) == 1 and s.light_count > 0
    r = lambert.render(s, width=32, height=32, aovs=["object_id"])
    assert (r.object_id == 0).any()


def test_a_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothing.toml"):
        lambert.load(tmp_path / "nothing.toml")


def test_a_scene_file_error_names_the_file_line_and_field(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text('[[camera]]\neye = [0, 0, 4]\nlook_at = [0, 0, 0]\n\n[[object]]\nshape = "sphere"\nradius = -1\n')
    with pytest.raises(ValueError) as e:
        lambert.load(p)
    message = str(e.value)
    assert "bad.toml:7" in message and "radius" in message, message


def test_a_bad_render_key_in_a_file_names_its_line(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[render]\nwidht = 10\n")
    with pytest.raises(ValueError, match=r"bad.toml:2.*did you mean 'width'"):
        lambert.load(p)


def test_an_unsupported_extension_is_a_value_error(tmp_path):
    p = tmp_path / "m.xyz"
    p.write_text("")
    with pytest.raises(ValueError, match="m.xyz"):
        lambert.load(p)


def test_from_dict_is_the_scene_file():
    d = {
        "background": [0.1, 0.2, 0.3],
        "render": {"width": 24, "height": 16},
        "camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
        "material": [{"name": "red", "ambient": [1, 0, 0], "diffuse": [0, 0, 0]}],
        "light": [{"type": "ambient", "intensity": 0.5}],
        "object": [{"shape": "sphere", "radius": 1, "material": "red"}],
    }
    s = lambert.Scene.from_dict(d)
    r = lambert.render(s)
    assert (r.width, r.height) == (24, 16)  # the dict's [render] table
    np.testing.assert_allclose(r.color[8, 12], [0.5, 0, 0], atol=1e-6)
    np.testing.assert_allclose(r.color[0, 0], [0.1, 0.2, 0.3], atol=1e-6)


def test_from_dict_accepts_numpy_values():
    s = lambert.Scene.from_dict({
        "camera": [{"eye": np.array([0.0, 0.0, 4.0]), "look_at": np.zeros(3)}],
        "object": [{"shape": "sphere", "radius": np.float32(1.0)}],
    })
    assert s.object_count == 1


def test_from_dict_errors_name_the_field():
    with pytest.raises(ValueError, match="fov_dg"):
        lambert.Scene.from_dict({"camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_dg": 30}]})
    with pytest.raises(ValueError, match="material 'nope'|nope"):
        lambert.Scene.from_dict({"object": [{"shape": "sphere", "radius": 1, "material": "nope"}]})
    with pytest.raises(TypeError, match="camera\\[0\\].eye"):
        lambert.Scene.from_dict({"camera": [{"eye": None, "look_at": [0, 0, 0]}]})


def test_add_material_and_light_use_the_scene_files_checks():
    s = lambert.Scene()
    with pytest.raises(ValueError, match="difuse"):
        s.add_material("x", difuse=[1, 0, 0])
    with pytest.raises(ValueError, match="shininess"):
        s.add_material("x", shininess=-1)
    assert s.add_material("x", diffuse=[1, 0, 0]) == 0
    with pytest.raises(ValueError, match="already exists"):
        s.add_material("x")
    with pytest.raises(ValueError, match="point|sun"):
        s.add_light("sun", direction=[0, -1, 0])
    with pytest.raises(ValueError, match="position"):
        s.add_light("point")
    s.add_light("directional", direction=[0, -1, 0])
    assert s.light_count == 1


def test_an_area_light_names_an_emitting_mesh_and_the_path_tracer_sees_it():
    s = lambert.Scene()
    s.add_material("lamp", diffuse=[0, 0, 0], emission=[5, 5, 5])
    s.add_material("floor", diffuse=[0.8, 0.8, 0.8])
    floor_v = np.array([[-1, 0, 1], [1, 0, 1], [1, 0, -1], [-1, 0, -1]], np.float32)
    s.add_mesh(floor_v, np.array([[0, 1, 2], [0, 2, 3]]), name="floor", material="floor")
    lamp_v = np.array([[-0.2, 1.0, -0.2], [-0.2, 1.0, 0.2], [0.2, 1.0, 0.2], [0.2, 1.0, -0.2]], np.float32)
    s.add_mesh(lamp_v, np.array([[0, 2, 1], [0, 3, 2]]), name="lamp", material="lamp")
    with pytest.raises(ValueError, match="no object"):
        s.add_light("area", object="nothing")
    with pytest.raises(ValueError, match="emits nothing"):
        s.add_light("area", object="floor")
    s.add_light("area", object="lamp")
    assert s.light_count == 1
    s.add_camera(eye=[0, 3, 1], look_at=[0, 0, 0])
    img = lambert.render(s, renderer="path", width=16, height=16, spp=64).color
    assert img.mean() > 0.01
    # Forward from the lamp: the same mean (light tracing converges to the path tracer).
    light = lambert.render(s, renderer="lighttrace", width=16, height=16, spp=256).color
    assert abs(light.mean() / img.mean() - 1) < 0.1


def test_add_mesh_checks_its_arrays():
    s = lambert.Scene()
    v, f = quad(0, 1, 0, 1)
    with pytest.raises(ValueError, match=r"vertices: expected shape \(N, 3\)"):
        s.add_mesh(v[:, :2], f)
    with pytest.raises(ValueError, match=r"faces\[1, 2\]: vertex index 4 is out of range"):
        s.add_mesh(v, [[0, 1, 2], [0, 2, 4]])
    with pytest.raises(ValueError, match="integer"):
        s.add_mesh(v, f.astype(np.float64))
    with pytest.raises(ValueError, match="normals: 3 rows for 4 vertices"):
        s.add_mesh(v, f, normals=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="not a finite"):
        s.add_mesh(np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]]), [[0, 1, 2]])
    with pytest.raises(ValueError, match="no material is named 'red'"):
        s.add_mesh(v, f, material="red")
    with pytest.raises(ValueError, match="index 3 does not exist"):
        s.add_mesh(v, f, material=3)
    with pytest.raises(ValueError, match="transform"):
        s.add_mesh(v, f, transform=np.zeros((4, 4)))
    assert s.object_count == 0
    assert s.add_mesh(v, f, transform=np.diag([2.0, 2, 2, 1])) == 0
    lo, hi = s.bounds
    np.testing.assert_allclose(lo, [0, 0, 0])
    np.testing.assert_allclose(hi, [2, 2, 0])


def test_vertex_colors_and_a_transform_reach_the_render():
    s = lambert.Scene()
    s.add_material("white", ambient=[1, 1, 1], diffuse=[1, 1, 1])
    v, f = quad(-1, 1, -1, 1)
    # Moved 1 back: the camera at z = 1 sees the plane at eye distance 2.
    t = np.eye(4)
    t[2, 3] = -1
    s.add_mesh(v, f, colors=np.tile([0.0, 1.0, 0.0], (4, 1)), material="white", transform=t)
    s.add_light("ambient")
    s.add_camera(eye=[0, 0, 1], look_at=[0, 0, 0], fov_deg=20)
    r = lambert.render(s, width=16, height=16, aovs=["z_eye", "albedo"])
    np.testing.assert_allclose(r.z_eye, -2, rtol=1e-5)
    np.testing.assert_allclose(r.albedo[8, 8], [0, 1, 0], atol=1e-6)


def test_a_scene_without_camera_says_so_and_frame_adds_one():
    s = lambert.Scene()
    s.add_mesh(*quad(0, 1, 0, 1))
    with pytest.raises(ValueError, match="no camera"):
        lambert.render(s, width=8, height=8)
    s.frame()
    assert len(s.cameras) == 1 and s.light_count > 0
    assert lambert.render(s, width=8, height=8, aovs=["object_id"]).object_id.min() == 0


def test_unknown_settings_are_value_errors_with_the_clis_message():
    s = two_quads()
    with pytest.raises(ValueError, match="invalid widht: .*did you mean 'width'"):
        lambert.render(s, widht=10)
    with pytest.raises(ValueError, match="invalid renderer"):
        lambert.render(s, renderer="pathtrace")
    with pytest.raises(ValueError, match="invalid spp"):
        lambert.render(s, spp=0)
    with pytest.raises(ValueError, match="invalid camera"):
        lambert.render(s, camera=5)
    with pytest.raises(ValueError, match="no camera is named 'x'"):
        lambert.render(s, camera="x")


def test_no_absolute_paths_in_messages_of_relative_loads(tmp_path):
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        (tmp_path / "bad.toml").write_text("[render]\nwidth = -1\n")
        with pytest.raises(ValueError, match=r"^bad.toml:2"):
            lambert.load("bad.toml")
    finally:
        os.chdir(cwd)
