"""Lambert's rasterizer beside pyrender's offscreen renderer (OpenGL through EGL; on a machine
without a GPU that is Mesa's llvmpipe, also a CPU renderer) on the same mesh, light and
camera, at 640 × 480 and 1920 × 1080.

    PYOPENGL_PLATFORM=egl python crates/lambert-py/bench/pyrender_compare.py [MESH] [--frames 50]

MESH defaults to ~/.cache/lambert-peers/inputs/sphere_20k.obj, else a trimesh icosphere of
20,480 faces. Both renderers get the same triangles and vertex normals (trimesh's), one
directional light and one pinhole camera: K and the world-from-camera pose are given to
``lambert.Camera.from_K`` and to ``pyrender.IntrinsicsCamera`` (whose principal point is
measured from the pixel corner, OpenCV's K from the pixel centre: c + 0.5).

Per frame, after warm-up, in alternation: pyrender's ``OffscreenRenderer.render`` (colour
and depth read back to numpy, as users call it) and ``lambert.render`` (raster, colour and
the ``z_eye`` AOV, both fetched as numpy arrays); for reference also Lambert's colour alone
(no AOV asked for). Reported: per-frame median and best time
of each, their ratio, and the depth difference on pixels both cover (pyrender's depth is the
eye-space distance along the view axis, −z_eye), which shows they drew the same view. At
pixel centres the two differ by the depth slope times a third of a pixel: pyrender's depth
is that of multisample 0 (blitted with GL_NEAREST), so it is compared a second time with a
Lambert render (untimed) whose pixel centres are moved onto that sample.

Threads: Lambert uses its default (all cores); llvmpipe uses its own pool (LP_NUM_THREADS,
default: all cores). pyrender always renders into a 4× multisampled framebuffer; Lambert's
raster is one sample per pixel (``--lambert-spp`` asks for more).
"""

import argparse
import os
import pathlib
import platform
import subprocess
import time

import numpy as np

DEFAULT_MESH = pathlib.Path.home() / ".cache/lambert-peers/inputs/sphere_20k.obj"
SIZES = [(640, 480), (1920, 1080)]
VFOV_DEG = 40.0
# Where the camera sits, seen from the centre (the automatic camera's direction).
VIEW = np.array([0.5, 0.4, 1.0])
# The way the light travels.
LIGHT_DIR = np.array([1.0, -1.2, -1.0])
# Sample 0 of the standard 4× multisample pattern (GL/D3D; llvmpipe's), pixels right and down
# from the pixel centre: (0.375, 0.125) from the bottom-left corner, y up.
SAMPLE0 = (-0.125, 0.375)


def cpu_model():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return platform.processor() or "unknown"
    for line in out.splitlines():
        if line.startswith("Model name:"):
            return line.split(":", 1)[1].strip()
    return "unknown"


def load_mesh(path):
    import trimesh

    if path is not None or DEFAULT_MESH.exists():
        p = pathlib.Path(path) if path is not None else DEFAULT_MESH
        return trimesh.load(p, force="mesh", process=False), p.name
    return trimesh.creation.icosphere(subdivisions=5), "icosphere (trimesh, subdivisions 5)"


def look_at_pose(eye, target, up=(0.0, 1.0, 0.0)):
    """World-from-camera, OpenGL axes (x right, y up, looking down −z)."""
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, y, z, eye
    return pose


def view(mesh):
    """The camera pose and near/far planes framing the mesh's bounding sphere at the
    vertical field of view (for the wider-than-tall sizes benchmarked)."""
    lo, hi = mesh.bounds
    center = (lo + hi) / 2
    r = 1.1 * np.linalg.norm(hi - lo) / 2
    d = r / np.sin(np.radians(VFOV_DEG) / 2)
    eye = center + VIEW / np.linalg.norm(VIEW) * d
    return look_at_pose(eye, center), d - r, d + r


def intrinsics(width, height):
    """K (OpenCV: pixel centres at integers) for the vertical field of view."""
    f = height / 2 / np.tan(np.radians(VFOV_DEG) / 2)
    return np.array([[f, 0, (width - 1) / 2], [0, f, (height - 1) / 2], [0, 0, 1]])


def stats(ms):
    ms = sorted(ms)
    return ms[len(ms) // 2], ms[0]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("mesh", nargs="?", help=f"a mesh file (default {DEFAULT_MESH} when it exists)")
    p.add_argument("--frames", type=int, default=50)
    p.add_argument("--warmup", type=int, default=5)
    p.add_argument("--lambert-spp", type=int, default=None, help="Lambert's samples per pixel (default: its own)")
    a = p.parse_args()
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

    import pyrender
    from OpenGL import GL

    import lambert

    mesh, name = load_mesh(a.mesh)
    pose, near, far = view(mesh)
    light = LIGHT_DIR / np.linalg.norm(LIGHT_DIR)

    # pyrender: the mesh (smooth: trimesh's vertex normals), a directional light shining
    # down its −z axis, the camera added per size.
    pr_scene = pyrender.Scene(ambient_light=[0.0, 0.0, 0.0], bg_color=[0.0, 0.0, 0.0, 1.0])
    pr_scene.add(pyrender.Mesh.from_trimesh(mesh, smooth=True))
    pr_scene.add(pyrender.DirectionalLight(color=[1.0, 1.0, 1.0], intensity=3.0),
                 pose=look_at_pose(np.zeros(3), light, up=(0.0, 0.0, 1.0) if abs(light[1]) > 0.99 else (0.0, 1.0, 0.0)))

    # Lambert: the same arrays and light.
    scene = lambert.Scene()
    scene.add_mesh(mesh.vertices, mesh.faces, normals=mesh.vertex_normals)
    scene.add_light("directional", direction=light.tolist(), intensity=1.0)

    settings = {"renderer": "raster", "aovs": ["z_eye"]}
    if a.lambert_spp is not None:
        settings["spp"] = a.lambert_spp
    colour_only = {k: v for k, v in settings.items() if k != "aovs"}

    print(f"CPU: {cpu_model()}, {os.cpu_count()} logical CPUs")
    print(f"mesh: {name}, {len(mesh.faces)} triangles")
    print(f"lambert {lambert.__version__}, threads default; pyrender {pyrender.__version__}, "
          f"PYOPENGL_PLATFORM={os.environ['PYOPENGL_PLATFORM']}, "
          f"LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', 'unset (llvmpipe: all cores)')}")
    rows = []
    for width, height in SIZES:
        K = intrinsics(width, height)
        cam = lambert.Camera.from_K(K, pose, width, height, convention="opengl", near=near, far=far)
        pr_cam = pyrender.IntrinsicsCamera(fx=K[0, 0], fy=K[1, 1], cx=K[0, 2] + 0.5, cy=K[1, 2] + 0.5,
                                           znear=near, zfar=far)
        node = pr_scene.add(pr_cam, pose=pose)
        renderer = pyrender.OffscreenRenderer(width, height)
        if not rows:
            print(f"OpenGL: {GL.glGetString(GL.GL_RENDERER).decode()}, {GL.glGetString(GL.GL_VERSION).decode()}")

        def pr_frame():
            return renderer.render(pr_scene)

        def lb_frame():
            r = lambert.render(scene, camera=cam, width=width, height=height, **settings)
            return r.color_u8, r.z_eye

        def lb_colour_frame():
            return lambert.render(scene, camera=cam, width=width, height=height, **colour_only).color_u8

        for _ in range(a.warmup):
            pr_frame()
            lb_frame()
            lb_colour_frame()
        pr_ms, lb_ms, lbc_ms = [], [], []
        for _ in range(a.frames):
            t = time.perf_counter()
            pr_color, pr_depth = pr_frame()
            pr_ms.append((time.perf_counter() - t) * 1e3)
            t = time.perf_counter()
            lb_color, z_eye = lb_frame()
            lb_ms.append((time.perf_counter() - t) * 1e3)
            t = time.perf_counter()
            lb_colour_frame()
            lbc_ms.append((time.perf_counter() - t) * 1e3)
        assert pr_color.shape == lb_color.shape == (height, width, 3)

        # The same view: depth on pixels both cover (pyrender: 0 for background; Lambert:
        # −inf), at Lambert's pixel centres and, by one more (untimed) Lambert render whose
        # pixel centres are moved there, at sample 0 of the 4× pattern, where pyrender's
        # depth comes from (its multisampled depth buffer is blitted with GL_NEAREST).
        K0 = K.copy()
        K0[0, 2] -= SAMPLE0[0]
        K0[1, 2] -= SAMPLE0[1]
        cam0 = lambert.Camera.from_K(K0, pose, width, height, convention="opengl", near=near, far=far)
        z_eye0 = lambert.render(scene, camera=cam0, width=width, height=height, **settings).z_eye
        pr_hit = pr_depth > 0
        depth = []
        for z in (z_eye, z_eye0):
            both = pr_hit & np.isfinite(z)
            diff = np.abs(pr_depth[both] - (-z[both]))
            depth.append((diff.max(), np.median(diff), int(both.sum()), int((pr_hit ^ np.isfinite(z)).sum())))
        pr_med, pr_best = stats(pr_ms)
        lb_med, lb_best = stats(lb_ms)
        rows.append((width, height, pr_med, pr_best, lb_med, lb_best, stats(lbc_ms)[0], depth))
        renderer.delete()
        pr_scene.remove_node(node)

    print()
    print(f"{a.frames} frames per size after {a.warmup} warm-up, alternating; times in ms per frame")
    print("| size | pyrender median | pyrender best | lambert median | lambert best | "
          "lambert / pyrender (median) | lambert / pyrender (best) | lambert colour only, median |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for w, h, pm, pb, lm, lb, lcm, _ in rows:
        print(f"| {w}x{h} | {pm:.2f} | {pb:.2f} | {lm:.2f} | {lb:.2f} | {lm / pm:.2f} | {lb / pb:.2f} | {lcm:.2f} |")
    print()
    print(f"depth |pyrender - (-z_eye)| on pixels both cover (the view is {far - near:.3f} deep, "
          f"from {near:.3f} to {far:.3f})")
    print("| size | sampled at | max | median | pixels both cover | pixels one covers |")
    print("| --- | --- | --- | --- | --- | --- |")
    for w, h, *_, depth in rows:
        for where, (dmax, dmed, n, only) in zip(["pixel centres", "4x sample 0"], depth):
            print(f"| {w}x{h} | {where} | {dmax:.2e} | {dmed:.2e} | {n} | {only} |")
    for w, h, pm, pb, lm, lb, _, depth in rows:
        print(f"RESULT pyrender_compare {name} {w}x{h} frames {a.frames} pyrender_median_ms {pm:.3f} "
              f"pyrender_best_ms {pb:.3f} lambert_median_ms {lm:.3f} lambert_best_ms {lb:.3f} "
              f"ratio_median {lm / pm:.3f} max_depth_diff_sample0 {depth[1][0]:.3e}")


if __name__ == "__main__":
    main()
