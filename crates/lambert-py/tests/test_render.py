"""Renders of analytic scenes: colour, depth, z_eye, distance, normals, ids."""

import numpy as np
import pytest

import lambert
from conftest import (EYE_Z, FAR, HEIGHT, LEFT_COLOR, NEAR, RIGHT_COLOR, WIDTH, pixel_plane_coords,
                      two_quads)

AOVS = ["depth", "z_eye", "distance", "normal_world", "albedo", "object_id", "material_id", "primitive_id"]


def test_quads_filling_the_view_give_their_colours(renderer):
    r = lambert.render(two_quads(), width=WIDTH, height=HEIGHT, renderer=renderer)
    c = r.color
    assert c.shape == (HEIGHT, WIDTH, 3) and c.dtype == np.float32
    np.testing.assert_allclose(c[:, : WIDTH // 2], np.broadcast_to(LEFT_COLOR, (HEIGHT, WIDTH // 2, 3)), atol=1e-6)
    np.testing.assert_allclose(c[:, WIDTH // 2 :], np.broadcast_to(RIGHT_COLOR, (HEIGHT, WIDTH // 2, 3)), atol=1e-6)


def test_srgb_is_the_encoded_colour(renderer):
    r = lambert.render(two_quads(), width=WIDTH, height=HEIGHT, renderer=renderer)
    u8 = r.color_u8
    assert u8.dtype == np.uint8 and u8.shape == (HEIGHT, WIDTH, 3)
    assert np.array_equal(u8, r.srgb())
    # sRGB's transfer function of 0.2 is 0.4845 -> 124 (of 255).
    expected = np.round(255 * np.where(np.array(LEFT_COLOR) <= 0.0031308, 12.92 * np.array(LEFT_COLOR),
                                       1.055 * np.array(LEFT_COLOR) ** (1 / 2.4) - 0.055))
    assert np.abs(u8[5, 5].astype(int) - expected).max() <= 1


def test_depth_z_eye_and_distance_follow_the_geometry(renderer):
    r = lambert.render(two_quads(), width=WIDTH, height=HEIGHT, renderer=renderer, aovs=AOVS)
    assert r.aovs == AOVS
    # Every pixel sees the plane z = 0 at eye-space z = -1.
    np.testing.assert_allclose(r.z_eye, -EYE_Z, rtol=1e-5)
    # The z-buffer value of eye-space z = -1: OpenGL's window depth (z_ndc + 1) / 2.
    z_e = -EYE_Z
    z_ndc = (-(FAR + NEAR) / (FAR - NEAR) * z_e - 2 * FAR * NEAR / (FAR - NEAR)) / -z_e
    np.testing.assert_allclose(r.depth, (z_ndc + 1) / 2, atol=1e-5)
    # The distance of the ray through each pixel centre to the plane.
    X, Y = pixel_plane_coords(WIDTH, HEIGHT)
    np.testing.assert_allclose(r.distance, np.sqrt(1 + X**2 + Y**2), rtol=1e-4)
    # The plane faces the camera.
    np.testing.assert_allclose(r.normals, np.broadcast_to([0, 0, 1], (HEIGHT, WIDTH, 3)), atol=1e-5)
    np.testing.assert_allclose(r.albedo[0, 0], [0, 0, 0], atol=1e-6)


def test_ids_name_the_object_material_and_triangle(renderer):
    s = two_quads(cover=False)
    r = lambert.render(s, width=WIDTH, height=HEIGHT, renderer=renderer, aovs=AOVS)
    for a in (r.object_id, r.material_id, r.primitive_id):
        assert a.dtype == np.uint32 and a.shape == (HEIGHT, WIDTH)
    X, Y = pixel_plane_coords(WIDTH, HEIGHT)
    inside = (np.abs(X) < 0.5 - 0.05) & (np.abs(Y) < 0.5 - 0.05)
    outside = (np.abs(X) > 0.5 + 0.05) | (np.abs(Y) > 0.5 + 0.05)
    left, right = inside & (X < -0.05), inside & (X > 0.05)
    assert left.sum() > 20 and right.sum() > 20 and outside.sum() > 100
    assert s.object_names == ["left", "right"] and s.material_names == ["left", "right"]
    assert (r.object_id[left] == 0).all() and (r.object_id[right] == 1).all()
    assert (r.material_id[left] == 0).all() and (r.material_id[right] == 1).all()
    # Each quad is two triangles split along its diagonal from (x0, y0) to (x1, y1).
    # Left quad: x in [-0.5, 0], y in [-0.5, 0.5]; its diagonal is y = 2 (x + 0.5) - 0.5.
    below_left = left & (Y < 2 * (X + 0.5) - 0.5 - 0.1)
    assert below_left.sum() > 5 and (r.primitive_id[below_left] == 0).all()
    above_left = left & (Y > 2 * (X + 0.5) - 0.5 + 0.1)
    assert above_left.sum() > 5 and (r.primitive_id[above_left] == 1).all()
    # The background.
    for a in (r.object_id, r.material_id, r.primitive_id):
        assert (a[outside] == lambert.NO_ID).all()
    assert (r.depth[outside] == 1).all()
    assert np.isneginf(r.z_eye[outside]).all() and np.isposinf(r.distance[outside]).all()


def test_an_aov_not_asked_for_is_an_error():
    r = lambert.render(two_quads(), width=8, height=6)
    with pytest.raises(ValueError, match="aovs=\\[\"depth\"\\]"):
        r.depth
    assert r.aovs == []


def test_a_camera_object_renders_as_the_scene_camera(renderer):
    s = two_quads(cover=False)
    cam = lambert.Camera(eye=[0.3, 0.2, 2], look_at=[0, 0, 0], fov_deg=50)
    a = lambert.render(s, cam, width=WIDTH, height=HEIGHT, renderer=renderer)
    index = s.add_camera(cam)
    b = lambert.render(s, index, width=WIDTH, height=HEIGHT, renderer=renderer)
    assert np.array_equal(a.color, b.color)
    # It sees something else than the scene's first camera.
    c = lambert.render(s, width=WIDTH, height=HEIGHT, renderer=renderer)
    assert not np.array_equal(a.color, c.color)


def test_settings_go_through_the_key_table():
    s = two_quads()
    r = lambert.render(s, width=16, height=12, spp=4, seed=3, threads=1, exposure=1.0, tonemap="reinhard")
    assert (r.width, r.height) == (16, 12)
    # exposure 1 doubles the colour before the tone map: 0.4 -> 0.4 / 1.4 for Reinhard.
    plain = lambert.render(s, width=16, height=12, tonemap="reinhard")
    assert (r.color_u8[0, 0] > plain.color_u8[0, 0]).all()
    np.testing.assert_allclose(r.color, plain.color, atol=1e-6)  # linear colour is before exposure


def test_threads_give_the_same_image(renderer):
    s = two_quads(cover=False)
    one = lambert.render(s, width=64, height=48, renderer=renderer, threads=1, spp=4)
    two = lambert.render(s, width=64, height=48, renderer=renderer, threads=2, spp=4)
    assert np.array_equal(one.color, two.color)


def test_progress_reports_every_tile():
    calls = []
    lambert.render(two_quads(), width=200, height=150, progress=lambda d, t: calls.append((d, t)))
    assert calls, "no progress reported"
    done, total = max(calls)
    assert done == total and all(t == total for _, t in calls)


def test_an_exception_in_the_progress_callback_stops_the_render():
    class Stop(Exception):
        pass

    def progress(done, total):
        raise Stop(f"{done}/{total}")

    with pytest.raises(Stop):
        lambert.render(two_quads(), width=200, height=150, renderer="raytrace", progress=progress)
