"""Scene.from_trimesh, when trimesh is installed (scripts/test_python.sh installs it)."""

import numpy as np
import pytest

import lambert

trimesh = pytest.importorskip("trimesh")


def test_a_trimesh_mesh_becomes_one_object():
    box = trimesh.creation.box(extents=[1, 2, 3])
    box.visual.vertex_colors = [255, 0, 0, 255]
    s = lambert.Scene.from_trimesh(box)
    assert (s.object_count, s.triangle_count) == (1, 12)
    np.testing.assert_allclose(s.bounds[0], [-0.5, -1, -1.5], atol=1e-6)
    s.frame()
    r = lambert.render(s, width=32, height=32, aovs=["object_id", "albedo"])
    hit = r.object_id == 0
    assert hit.sum() > 50
    # The default material's diffuse 0.8 times the vertex colour.
    np.testing.assert_allclose(r.albedo[hit], np.broadcast_to([0.8, 0, 0], (hit.sum(), 3)), atol=1e-6)


def test_a_trimesh_scene_keeps_its_transforms_and_colours():
    ts = trimesh.Scene()
    a = trimesh.creation.box(extents=[1, 1, 1])
    a.visual = trimesh.visual.TextureVisuals(material=trimesh.visual.material.PBRMaterial(
        baseColorFactor=[0.25, 0.5, 1.0, 1.0]))
    ts.add_geometry(a, node_name="a", transform=trimesh.transformations.translation_matrix([3, 0, 0]))
    ts.add_geometry(trimesh.creation.icosphere(subdivisions=1), node_name="b")
    s = lambert.Scene.from_trimesh(ts)
    assert sorted(s.object_names) == ["a", "b"]
    lo, hi = s.bounds
    np.testing.assert_allclose(hi[0], 3.5, atol=1e-6)
    np.testing.assert_allclose(lo[0], -1, atol=1e-6)
    assert len(s.material_names) == 2  # the box's base colour, the sphere's default
    s.frame()
    r = lambert.render(s, width=64, height=32, aovs=["object_id", "albedo"])
    box = r.object_id == s.object_names.index("a")
    assert box.sum() > 20
    # trimesh keeps the base colour as 8 bits: 0.25 -> 64, 0.5 -> 128.
    np.testing.assert_allclose(r.albedo[box], np.broadcast_to([64 / 255, 128 / 255, 1], (box.sum(), 3)), atol=1e-6)


def test_other_objects_are_type_errors():
    with pytest.raises(TypeError, match="trimesh.Trimesh"):
        lambert.Scene.from_trimesh([1, 2, 3])


def test_texture_images_become_textures():
    PIL = pytest.importorskip("PIL.Image", reason="pillow is not installed")
    # A quad whose texture is red on the left half, blue on the right (uv (0, 0) bottom left).
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=float)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    pixels = np.zeros((2, 2, 3), dtype=np.uint8)
    pixels[:, 0] = [255, 0, 0]
    pixels[:, 1] = [0, 0, 255]
    for material in (trimesh.visual.material.SimpleMaterial(image=PIL.fromarray(pixels)),
                     trimesh.visual.material.PBRMaterial(baseColorTexture=PIL.fromarray(pixels))):
        quad = trimesh.Trimesh(v, f, visual=trimesh.visual.TextureVisuals(uv=uv, material=material), process=False)
        s = lambert.Scene.from_trimesh(quad)
        s.add_camera(eye=[0, 0, 2], look_at=[0, 0, 0], fov_deg=40)
        r = lambert.render(s, width=40, height=20, aovs=["albedo"], texture_filter="nearest")
        left, right = r.albedo[10, 16], r.albedo[10, 24]
        # (A simple material multiplies its texture by its diffuse colour, 0.4 by default.)
        assert left[0] > 0.3 and left[2] < 0.01, (type(material).__name__, left)
        assert right[2] > 0.3 and right[0] < 0.01, (type(material).__name__, right)


def test_array_textures_of_add_material():
    s = lambert.Scene()
    grey = np.full((4, 4), 128, dtype=np.uint8)
    s.add_material("m", diffuse=[1, 1, 1], diffuse_texture=np.dstack([grey, grey * 0, grey * 0]))
    s.add_mesh([[-1, -1, 0], [1, -1, 0], [1, 1, 0]], [[0, 1, 2]], uvs=[[0, 0], [1, 0], [1, 1]], material="m")
    s.add_camera(eye=[0, 0, 3], look_at=[0.3, -0.3, 0])
    r = lambert.render(s, width=16, height=16, aovs=["albedo"])
    hit = r.albedo[..., 0] > 0
    # 8-bit colour textures are sRGB: code 128 is linear 0.2158.
    np.testing.assert_allclose(r.albedo[hit][:, 0], 0.21586, atol=1e-4)
    with pytest.raises(ValueError, match="material.diffuse_texture: expected an H × W"):
        s.add_material("bad", diffuse_texture=np.zeros((2, 2, 7), dtype=np.uint8))
    with pytest.raises(TypeError, match="uint8 or float"):
        s.add_material("bad2", diffuse_texture=np.zeros((2, 2), dtype=np.int64))
