"""Shared scenes of the Python tests: analytic, so every expected value follows from the
geometry."""

import numpy as np
import pytest

import lambert

# The view: a camera at z = 1 looking down -z with a 90° vertical field of view, so the
# plane z = 0 is seen at eye distance 1 and the image spans y in [-1, 1] there.
EYE_Z = 1.0
NEAR, FAR = 0.1, 10.0
WIDTH, HEIGHT = 40, 30
# The quads' colour under an ambient light of 1: exactly their ambient reflectance.
LEFT_COLOR = [0.2, 0.4, 0.6]
RIGHT_COLOR = [0.7, 0.3, 0.1]


def quad(x0, x1, y0, y1):
    """Two counter-clockwise triangles covering [x0, x1] × [y0, y1] at z = 0."""
    v = np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], dtype=np.float64)
    f = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    return v, f


def two_quads(cover=True):
    """Two quads side by side at z = 0 (left x < 0, right x > 0), lit by an ambient light
    only. With ``cover`` they fill the view; otherwise they cover |x|, |y| <= 0.5."""
    s = lambert.Scene()
    s.add_material("left", ambient=LEFT_COLOR, diffuse=[0, 0, 0])
    s.add_material("right", ambient=RIGHT_COLOR, diffuse=[0, 0, 0])
    e = 3.0 if cover else 0.5
    s.add_mesh(*quad(-e, 0, -e, e), material="left", name="left")
    s.add_mesh(*quad(0, e, -e, e), material="right", name="right")
    s.add_light("ambient", color=[1, 1, 1], intensity=1)
    s.add_camera(eye=[0, 0, EYE_Z], look_at=[0, 0, 0], fov_deg=90, near=NEAR, far=FAR)
    return s


def pixel_plane_coords(width, height):
    """Where each pixel centre's ray meets the plane at eye distance 1: (X, Y) arrays."""
    aspect = width / height
    x = (2 * (np.arange(width) + 0.5) / width - 1) * aspect
    y = 1 - 2 * (np.arange(height) + 0.5) / height
    return np.meshgrid(x, y)


@pytest.fixture(params=["raster", "raytrace"])
def renderer(request):
    return request.param
