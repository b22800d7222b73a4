"""Cameras from keys and from K + pose, and back."""

import numpy as np
import pytest

import lambert
from conftest import two_quads

# OpenCV axes are OpenGL's with y and z flipped.
FLIP = np.diag([1.0, -1.0, -1.0, 1.0])


def test_k_and_pose_round_trip_in_both_conventions():
    K = np.array([[120.0, 0, 30.5], [0, 110.0, 21.0], [0, 0, 1]])
    pose_cv = np.eye(4)
    pose_cv[:3, 3] = [0.5, -0.2, 3.0]
    for convention, pose in (("opencv", pose_cv), ("opengl", pose_cv @ FLIP)):
        cam = lambert.Camera.from_K(K, pose, 64, 48, convention=convention)
        np.testing.assert_allclose(cam.K(64, 48), K, rtol=1e-4)
        np.testing.assert_allclose(cam.pose("opencv"), pose_cv, atol=1e-5)
        np.testing.assert_allclose(cam.pose("opengl"), pose_cv @ FLIP, atol=1e-5)
        np.testing.assert_allclose(cam.eye, [0.5, -0.2, 3.0], atol=1e-5)


def test_a_k_camera_projects_points_where_k_says():
    # OpenCV camera at the origin looking down +z_cv = -z_world... here the identity OpenGL
    # pose at z = 1 looking down -z: the world point (X, Y, 0) is at depth 1.
    K = np.array([[20.0, 0, 19.5], [0, 20.0, 14.5], [0, 0, 1]])
    pose = np.eye(4)
    pose[2, 3] = 1.0
    cam = lambert.Camera.from_K(K, pose, 40, 30, convention="opengl")
    s = two_quads(cover=False)  # quads over |x|, |y| <= 0.5 at z = 0
    r = lambert.render(s, cam, width=40, height=30, aovs=["object_id"])
    seen = r.object_id != lambert.NO_ID
    cols = np.where(seen.any(axis=0))[0]
    rows = np.where(seen.any(axis=1))[0]
    # x = ±0.5 projects to u = 19.5 ± 10: columns 10 ..= 29; y likewise rows 5 ..= 24.
    assert (cols.min(), cols.max()) == (10, 29)
    assert (rows.min(), rows.max()) == (5, 24)


def test_bad_cameras_are_value_errors():
    with pytest.raises(ValueError, match="look_at|eye"):
        lambert.Camera(eye=[0, 0, 0], look_at=[0, 0, 0])
    with pytest.raises(ValueError, match="K"):
        lambert.Camera.from_K(np.array([[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]]), np.eye(4), 8, 8)
    with pytest.raises(ValueError, match="convention"):
        lambert.Camera.from_K(np.eye(3), np.eye(4), 8, 8, convention="directx")
    with pytest.raises(ValueError, match="orthographic"):
        lambert.Camera(eye=[0, 0, 1], look_at=[0, 0, 0], projection="orthographic").K(8, 8)


def test_project_matches_the_render_and_unproject_inverts_it():
    s = two_quads(cover=False)  # quads over |x|, |y| <= 0.5 at z = 0
    cam = lambert.Camera(eye=[0.2, -0.1, 1.5], look_at=[0, 0, 0], fov_deg=60, near=0.1, far=10)
    r = lambert.render(s, cam, width=40, height=30, aovs=["object_id", "depth"])
    corners = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]])
    w = cam.project(corners, 40, 30)
    seen = r.object_id != lambert.NO_ID
    cols, rows = np.where(seen.any(axis=0))[0], np.where(seen.any(axis=1))[0]
    # The rendered extent lies within the projected corners' box, to a pixel.
    assert abs(cols.min() - w[:, 0].min()) <= 1 and abs(cols.max() + 1 - w[:, 0].max()) <= 1
    assert abs(rows.min() - w[:, 1].min()) <= 1 and abs(rows.max() + 1 - w[:, 1].max()) <= 1
    np.testing.assert_allclose(cam.unproject(w, 40, 30), corners, atol=1e-4)
    # A pixel centre and its depth give the point on the quad.
    j, i = 15, 20
    p = cam.unproject([[i + 0.5, j + 0.5, r.depth[j, i]]], 40, 30)[0]
    assert abs(p[2]) < 1e-3
    # A point behind the camera has no window position.
    assert np.isnan(cam.project([[0.2, -0.1, 3]], 40, 30)).all()


def test_panoramic_cameras_render_with_the_ray_tracer_and_have_no_matrix():
    s = two_quads(cover=False)
    cam = lambert.Camera(eye=[0, 0, 1], look_at=[0, 0, 0], projection="spherical")
    r = lambert.render(s, cam, width=32, height=16, renderer="raytrace", aovs=["object_id"])
    # The quads in front of the eye fill the middle of the equirect (longitude 0 is the view).
    assert r.object_id[8, 16] != lambert.NO_ID and r.object_id[0, 0] == lambert.NO_ID
    with pytest.raises(ValueError, match="spherical"):
        cam.project([[0, 0, 0]], 32, 16)
    with pytest.raises(ValueError, match="rasterizer cannot render projection \"spherical\""):
        lambert.render(s, cam, width=32, height=16, renderer="raster")
    cyl = lambert.Camera(eye=[0, 0, 1], look_at=[0, 0, 0], projection="cylindrical", hfov_deg=120)
    with pytest.raises(ValueError, match="cylindrical"):
        cyl.clip_from_world(2.0)
