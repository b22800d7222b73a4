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
