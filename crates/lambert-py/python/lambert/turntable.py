"""Turntables (``lambert.turntable``): a camera orbit around a scene, every frame rendered by
:func:`lambert.render`, optionally written as a GIF or MP4 through imageio (optional)."""

import math
import operator
import os

import numpy as np

# The automatic camera's constants (crates/lambert/src/load/auto.rs: FOV_DEG, FRAME_MARGIN,
# DEFAULT_ASPECT), so a turntable frames a scene as `lambert render model.ply` does.
_FOV_DEG = 40.0
_FRAME_MARGIN = 1.1
_DEFAULT_ASPECT = 4.0 / 3.0
_WRITERS = (".gif", ".mp4")


def _sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _unit(v, what):
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if not n > 0 or not math.isfinite(n):
        raise ValueError(f"turntable: {what} must be a finite non-zero vector, got {v}")
    return [v[0] / n, v[1] / n, v[2] / n]


def _sphere(scene, center):
    """The orbit's centre and the radius of a sphere about it that holds the scene's bounds
    (times the margin). Empty or non-finite bounds count as the unit sphere at the origin, a
    point-sized box as a sphere of radius 1 about it (as the automatic camera does)."""
    lo, hi = scene.bounds
    box = all(math.isfinite(v) for v in (*lo, *hi)) and all(a <= b for a, b in zip(lo, hi))
    if center is None:
        center = [(a + b) / 2 for a, b in zip(lo, hi)] if box else [0.0, 0.0, 0.0]
    center = [float(v) for v in center]
    if len(center) != 3 or not all(math.isfinite(v) for v in center):
        raise ValueError(f"turntable: center must be 3 finite numbers, got {center}")
    radius = 0.0
    if box:
        for i in range(8):
            corner = [hi[k] if i >> k & 1 else lo[k] for k in range(3)]
            radius = max(radius, math.dist(corner, center))
    if not radius > 1e-6 * max(1.0, math.hypot(*center)):
        radius = 1.0
    return center, _FRAME_MARGIN * radius


def _cameras(scene, frames, elevation, distance, center, fov, up, aspect):
    """The orbit's cameras (see :func:`turntable`) for images of ``aspect`` = width / height."""
    from ._lambert import Camera

    if not -90.0 < elevation < 90.0:
        raise ValueError(f"turntable: elevation must lie in (-90, 90) degrees, got {elevation}")
    if not 0.0 < fov < 180.0:
        raise ValueError(f"turntable: fov must lie in (0, 180) degrees, got {fov}")
    center, r = _sphere(scene, center)
    half_v = math.radians(fov) / 2
    half = min(half_v, math.atan(aspect * math.tan(half_v)))
    d = r / math.sin(half) if distance is None else float(distance)
    if not d > 0 or not math.isfinite(d):
        raise ValueError(f"turntable: distance must be a positive number, got {distance}")
    # The orbit's frame: u up, a (the azimuth-0 direction: +z projected off u, else +x)
    # and b = u × a, a quarter turn on (counter-clockwise seen from above).
    u = _unit([float(v) for v in up], "up")
    ref = [0.0, 0.0, 1.0] if abs(u[2]) < 0.9 else [1.0, 0.0, 0.0]
    dot = ref[0] * u[0] + ref[1] * u[1] + ref[2] * u[2]
    a = _unit(_sub(ref, [dot * u[0], dot * u[1], dot * u[2]]), "up")
    b = _cross(u, a)
    el = math.radians(elevation)
    near, far = max(d - r, 1e-3 * d), d + r
    cameras = []
    for i in range(frames):
        az = 2 * math.pi * i / frames
        h = [math.cos(az) * a[k] + math.sin(az) * b[k] for k in range(3)]
        eye = [center[k] + d * (math.cos(el) * h[k] + math.sin(el) * u[k]) for k in range(3)]
        cameras.append(Camera(eye=eye, look_at=center, up=u, fov_deg=fov, near=near, far=far,
                              name=f"turntable {i}"))
    return cameras


def _write(path, frames, fps, loop):
    """Writes the frames to ``path`` (``.gif`` through imageio's pillow plugin, ``.mp4``
    through imageio-ffmpeg)."""
    ext = os.path.splitext(path)[1].lower()
    try:
        import imageio.v3 as iio
    except ImportError as e:
        raise ImportError(f"turntable: writing {ext} needs imageio >= 2.16 (pip install imageio)") from e
    if ext == ".gif":
        try:
            import PIL  # noqa: F401 (imageio's GIF writer)
        except ImportError as e:
            raise ImportError("turntable: writing .gif needs pillow (pip install pillow)") from e
        # Pillow: duration in ms per frame; loop=0 repeats forever, no loop plays once.
        keys = {"loop": 0} if loop else {}
        iio.imwrite(path, np.stack(frames), plugin="pillow", extension=".gif", duration=1000.0 / fps, **keys)
    else:
        try:
            import imageio_ffmpeg  # noqa: F401 (imageio's FFMPEG plugin)
        except ImportError as e:
            raise ImportError("turntable: writing .mp4 needs imageio-ffmpeg (pip install imageio-ffmpeg)") from e
        # (H.264 in yuv420p needs even sizes; imageio's default rounds them to 16 pixels.)
        iio.imwrite(path, np.stack(frames), plugin="FFMPEG", extension=".mp4", fps=fps, macro_block_size=2)


def turntable(scene, path=None, *, frames=36, elevation=20.0, distance=None, center=None, fov=None,
              up=(0, 1, 0), fps=12, loop=True, **render_kwargs):
    """Renders ``frames`` views of ``scene`` from a camera orbiting it once, and returns them
    as sRGB frames (:attr:`Result.color_u8`: H × W × 3 uint8, one per view). With ``path``
    (``.gif`` or ``.mp4``) they are also written there, at ``fps`` frames per second; a GIF
    repeats forever when ``loop`` (MP4 files ignore it). GIF frames are palette-quantized
    (by pillow); MP4 frames are H.264 (imageio-ffmpeg's default codec), an odd width or
    height rounded up to even by resizing.

    The orbit: frame i looks at ``center`` from the azimuth 360° · i / ``frames`` and
    ``elevation`` degrees above the plane normal to ``up``, at ``distance`` from ``center``,
    through a perspective camera of vertical field of view ``fov`` degrees (default 40°, the
    automatic camera's). Frame 0 is on the +z side of ``center`` for ``up`` = +y (for
    another ``up``, +z or, when ``up`` is near ±z, +x made normal to it); the camera turns
    counter-clockwise seen from above (by the right hand about ``up``), and the last frame
    stops one step short of frame 0, so a looping file repeats no frame.

    By default the orbit keeps the whole scene in view, the way the automatic camera of a
    bare model frames it: ``center`` is the centre of ``scene.bounds``, r = 1.1 × the
    radius of the smallest sphere about ``center`` holding the bounding box, and
    ``distance`` = r / sin θ with θ = min(fov / 2, atan(aspect · tan(fov / 2))) (half the
    smaller field of view; aspect = width / height), so that sphere, which every view of
    the orbit sees whole, touches the image border. The near and far planes are
    distance ∓ r (near at least distance / 1000).

    ``render_kwargs`` go to every :func:`lambert.render` call (``width``, ``height``,
    ``renderer``, ``spp``, ``aovs``, ...); the scene is prepared by the first frame and
    reused by the others. Without both ``width`` and ``height`` the aspect is the first
    frame's (frame 0 is rendered again when it differs from the assumed 4:3).

    Needs ``imageio`` only to write files: ``pillow`` for GIFs, ``imageio-ffmpeg`` for MP4s
    (an ``ImportError`` names the missing package); other extensions raise ``ValueError``.

    >>> s = lambert.Scene.from_dict({
    ...     "light": [{"type": "directional", "direction": [-1, -1, -1]}],
    ...     "object": [{"shape": "box", "min": [-1, -0.5, -0.2], "max": [1, 0.5, 0.2]}],
    ... })
    >>> views = lambert.turntable(s, frames=4, width=32, height=24)
    >>> len(views), views[0].shape, views[0].dtype.name
    (4, (24, 32, 3), 'uint8')
    >>> bool((views[0] != views[1]).any())   # a quarter turn later the box shows its end
    True
    """
    if path is not None:
        path = os.fspath(path)
        ext = os.path.splitext(path)[1].lower()
        if ext not in _WRITERS:
            raise ValueError(f"turntable: cannot write '{ext or path}' files (expected one of {', '.join(_WRITERS)})")
    try:
        count = operator.index(frames)
    except TypeError:
        count = 0
    if count < 1:
        raise ValueError(f"turntable: frames must be a positive integer, got {frames!r}")
    if path is not None and not fps > 0:
        raise ValueError(f"turntable: fps must be positive, got {fps!r}")
    if "camera" in render_kwargs:
        raise TypeError("turntable: the orbit sets the camera; do not pass camera=")
    from ._lambert import render

    fov = _FOV_DEG if fov is None else float(fov)
    width, height = render_kwargs.get("width"), render_kwargs.get("height")
    known = width is not None and height is not None
    aspect = width / height if known and height > 0 else _DEFAULT_ASPECT
    args = (scene, count, float(elevation), distance, center, fov, up)
    cameras = _cameras(*args, aspect)
    first = render(scene, camera=cameras[0], **render_kwargs)
    if not known and first.width / first.height != aspect:
        cameras = _cameras(*args, first.width / first.height)
        first = render(scene, camera=cameras[0], **render_kwargs)
    views = [first.color_u8]
    views += [render(scene, camera=c, **render_kwargs).color_u8 for c in cameras[1:]]
    if path is not None:
        _write(path, views, fps, loop)
    return views
