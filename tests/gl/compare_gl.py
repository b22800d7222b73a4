#!/usr/bin/env python3
"""Independent cross-check of Lambert's rasterizer against OpenGL (Mesa llvmpipe, EGL).

One scene is rendered twice, with the same matrices and the same per-pixel Blinn-Phong shader:

  * a displaced icosphere (subdivision 5, 20,480 triangles, the peers' sphere_20k from
    ../shared/bench/peers/make_inputs.py) and a rotated cube that cuts into it, 256x192,
    camera at (0.6, 0.9, 3.4) looking at (0.15, 0.05, 0), 42 deg vertical fov, near 0.5,
    far 10, one ambient (0.1) and one directional light (intensity 1);
  * shading, per object of albedo A (world space, model matrix = identity):
        N = normalize(interpolated normal), L = -light_direction, V = normalize(eye - P),
        H = normalize(L + V)
        c = 0.1*A + 0.8*A*max(N.L, 0) + 0.5*max(N.H, 0)^32*[N.L > 0],  clamped to [0, 1]
    (Lambert: ambient light 0.1 with material ambient = A, diffuse = 0.8*A, specular 0.5,
    shininess 32, Blinn specular, Phong shading, single-sided).

GL side: moderngl standalone context on EGL (must be llvmpipe), an FBO with an RGBA32F colour
attachment (no 8-bit rounding), an R32F attachment holding object id + 1 and a 24-bit depth
renderbuffer, depth test LESS, no culling, no multisampling. GL's window y is bottom-up, so
every read-back is flipped to Lambert's top-down rows.

Lambert side: the script writes the meshes as binary PLY files and a scene TOML
(docs/scene-format.md) into --out, runs
    lambert render scene.toml -o lambert.exr --aov depth --aov object_id --quiet
and reads the EXR (pip package OpenEXR): R, G, B linear colour (clamped here like the GL
shader clamps), depth.Z = window depth (z_ndc + 1)/2, object_id.id = u32 (0xFFFFFFFF = none).

Assertions (exit status 1 if any fails; every figure is printed):
  * coverage differs on at most 0.1 % of the pixels,
  * window depth agrees to 1e-5 on every pixel both cover,
  * the object id agrees on at least 99.9 % of the pixels both cover,
  * colour differs by at most 2/255 (every channel) on at least 99.9 % of the pixels.

`--self-test` replaces Lambert by the GL render itself, written to an EXR in Lambert's layout
(top-down rows) and read back: this checks the EXR reading, the flips and the comparison.

Run: bash scripts/gl_check.sh   (or: python tests/gl/compare_gl.py --lambert target/release/lambert)
Exit status: 0 pass, 1 a check failed, 2 the renders could not be made.
"""
import argparse
import os
import subprocess
import sys

import numpy as np

W, H = 256, 192
EYE = (0.6, 0.9, 3.4)
TARGET = (0.15, 0.05, 0.0)
UP = (0.0, 1.0, 0.0)
VFOV_DEG = 42.0
NEAR, FAR = 0.5, 10.0
LIGHT_DIR = (-0.45, -0.75, -0.5)  # the way the light travels; normalized below
AMBIENT = 0.1
ALBEDOS = [(0.9, 0.6, 0.3), (0.3, 0.55, 0.9)]  # sphere, cube
NO_ID = 0xFFFFFFFF

COVERAGE_MAX_FRACTION = 0.001
DEPTH_TOLERANCE = 1e-5
ID_MIN_AGREEMENT = 0.999
COLOR_TOLERANCE = 2.0 / 255.0
COLOR_MIN_FRACTION = 0.999


def f32(x):
    """Rounds to float32 (Lambert reads every scene number as f32), returned as float64."""
    return np.float64(np.float32(x))


def vec(t):
    return np.array([f32(x) for x in t], dtype=np.float64)


# ---------------------------------------------------------------- geometry
def icosphere(level):
    """make_inputs.py's displaced icosphere: positions, area-weighted normals, CCW faces."""
    t = (1.0 + 5.0 ** 0.5) / 2.0
    v = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                  [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], np.float64)
    f = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
                  [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
                  [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]], np.int64)
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(level):
        nv = len(v)
        e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        _, first, inv = np.unique(e[:, 0] * (nv + 1) + e[:, 1], return_index=True, return_inverse=True)
        mid = v[e[first, 0]] + v[e[first, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = inv.reshape(3, len(f)).T + nv
        a, b, c = f.T
        ab, bc, ca = m.T
        f = np.stack([np.stack([a, ab, ca], 1), np.stack([b, bc, ab], 1), np.stack([c, ca, bc], 1),
                      np.stack([ab, bc, ca], 1)], 1).reshape(-1, 3)
        v = np.concatenate([v, mid])
    r = 1.0 + 0.1 * np.sin(5 * v[:, 0]) * np.sin(5 * v[:, 1]) * np.sin(5 * v[:, 2])
    p = v * r[:, None]
    fn = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    n = np.zeros_like(p)
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return p.astype(np.float32), n.astype(np.float32), f.astype(np.int32)


def rotated_cube(center, half, axis, angle_deg):
    """A cube with one flat normal per face (24 vertices, 12 CCW-outward triangles)."""
    axis = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    a = np.radians(angle_deg)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rot = np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * (k @ k)
    pos, nrm, faces = [], [], []
    for ax in range(3):
        for s in (1.0, -1.0):
            n = np.zeros(3)
            n[ax] = s
            u = np.zeros(3)
            u[(ax + 1) % 3] = 1.0
            w = np.cross(n, u)
            base = len(pos)
            for cu, cw in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos.append(rot @ ((n + cu * u + cw * w) * half) + center)
                nrm.append(rot @ n)
            faces += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    p, n, f = np.array(pos), np.array(nrm), np.array(faces)
    fn = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    assert (np.einsum("ij,ij->i", fn, p[f].mean(1) - center) > 0).all(), "cube winding"
    return p.astype(np.float32), n.astype(np.float32), f.astype(np.int32)


def scene_meshes():
    return [icosphere(5), rotated_cube(np.array([0.72, 0.42, 0.62]), 0.38, (1.0, 2.0, 0.5), 33.0)]


def write_ply(path, v, n, f):
    hdr = ("ply\nformat binary_little_endian 1.0\n"
           f"element vertex {len(v)}\n"
           "property float x\nproperty float y\nproperty float z\n"
           "property float nx\nproperty float ny\nproperty float nz\n"
           f"element face {len(f)}\n"
           "property list uchar int vertex_indices\nend_header\n").encode()
    face = np.zeros(len(f), dtype=[("c", "u1"), ("i", "<i4", (3,))])
    face["c"] = 3
    face["i"] = f
    with open(path, "wb") as fh:
        fh.write(hdr)
        fh.write(np.concatenate([v, n], 1).astype("<f4").tobytes())
        fh.write(face.tobytes())


# ---------------------------------------------------------------- matrices (bench_gl.py's)
def light_to():
    d = vec(LIGHT_DIR)
    return -d / np.linalg.norm(d)


def look_at(eye, target, up):
    fwd = target - eye
    fwd = fwd / np.linalg.norm(fwd)
    s = np.cross(fwd, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, fwd)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -fwd
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fovy_deg, aspect, near, far):
    f = 1.0 / np.tan(np.radians(fovy_deg) / 2)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1
    return m


# ---------------------------------------------------------------- OpenGL
VS = """
#version 330
uniform mat4 u_mvp;
in vec3 in_pos;
in vec3 in_nrm;
out vec3 v_pos;
out vec3 v_nrm;
void main() {
    v_pos = in_pos;
    v_nrm = in_nrm;
    gl_Position = u_mvp * vec4(in_pos, 1.0);
}
"""

FS = """
#version 330
uniform vec3 u_eye;
uniform vec3 u_L;
uniform vec3 u_albedo;
uniform float u_ambient;
uniform float u_id;
in vec3 v_pos;
in vec3 v_nrm;
layout(location = 0) out vec4 f_color;
layout(location = 1) out float f_id;
void main() {
    vec3 N = normalize(v_nrm);
    vec3 L = u_L;
    float ndl = max(dot(N, L), 0.0);
    vec3 V = normalize(u_eye - v_pos);
    vec3 H = normalize(L + V);
    float spec = (ndl > 0.0) ? pow(max(dot(N, H), 0.0), 32.0) : 0.0;
    vec3 c = u_ambient * u_albedo + 0.8 * u_albedo * ndl + vec3(0.5 * spec);
    f_color = vec4(clamp(c, 0.0, 1.0), 1.0);
    f_id = u_id + 1.0;
}
"""


def render_gl(meshes):
    """Returns (colour HxWx3, depth HxW, object id HxW u32) with row 0 at the top."""
    import moderngl
    ctx = moderngl.create_standalone_context(backend="egl")
    renderer = ctx.info["GL_RENDERER"]
    print(f"GL: {renderer} / {ctx.info['GL_VERSION']} (moderngl {moderngl.__version__})")
    if "llvmpipe" not in renderer:
        raise RuntimeError(f"expected Mesa llvmpipe, got {renderer}")
    prog = ctx.program(vertex_shader=VS, fragment_shader=FS)
    eye = vec(EYE)
    mvp = perspective(f32(VFOV_DEG), W / H, f32(NEAR), f32(FAR)) @ look_at(eye, vec(TARGET), vec(UP))
    prog["u_mvp"].write(np.ascontiguousarray(mvp.T, dtype="f4").tobytes())
    prog["u_eye"].value = tuple(map(float, eye))
    prog["u_L"].value = tuple(map(float, light_to()))
    prog["u_ambient"].value = AMBIENT
    color = ctx.renderbuffer((W, H), 4, dtype="f4")
    ids = ctx.renderbuffer((W, H), 1, dtype="f4")
    depth = ctx.depth_renderbuffer((W, H))
    fbo = ctx.framebuffer(color_attachments=[color, ids], depth_attachment=depth)
    fbo.use()
    ctx.viewport = (0, 0, W, H)
    fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.disable(moderngl.CULL_FACE)
    ctx.depth_func = "<"
    for i, (v, n, f) in enumerate(meshes):
        vbo = ctx.buffer(np.concatenate([v, n], 1).astype("f4").tobytes())
        ibo = ctx.buffer(f.astype("u4").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_nrm")], index_buffer=ibo, index_element_size=4)
        prog["u_albedo"].value = tuple(map(float, vec(ALBEDOS[i])))
        prog["u_id"].value = float(i)
        vao.render(moderngl.TRIANGLES)
    ctx.finish()
    rgba = np.frombuffer(fbo.read(components=4, dtype="f4", attachment=0), np.float32).reshape(H, W, 4)
    idf = np.frombuffer(fbo.read(components=1, dtype="f4", attachment=1), np.float32).reshape(H, W)
    z = np.frombuffer(fbo.read(components=1, attachment=-1, dtype="f4"), np.float32).reshape(H, W)
    gl_id = np.where(idf > 0.5, np.round(idf).astype(np.int64) - 1, NO_ID).astype(np.uint32)
    return rgba[::-1, :, :3].copy(), z[::-1].copy(), gl_id[::-1].copy()


# ---------------------------------------------------------------- Lambert
def fmt(x):
    return repr(float(x))


def triple(t):
    return "[" + ", ".join(fmt(x) for x in t) + "]"


def write_scene(out_dir, meshes):
    names = ["sphere", "cube"]
    for name, (v, n, f) in zip(names, meshes):
        write_ply(os.path.join(out_dir, f"{name}.ply"), v, n, f)
    lines = [
        "# Written by tests/gl/compare_gl.py: the OpenGL cross-check scene.",
        "background = [0.0, 0.0, 0.0]",
        "",
        "[render]",
        f"width = {W}",
        f"height = {H}",
        "spp = 1",
        'shading = "phong"',
        'specular = "blinn"',
        "cull_backfaces = false",
        "",
        "[[camera]]",
        'name = "gl"',
        f"eye = {triple(EYE)}",
        f"look_at = {triple(TARGET)}",
        f"up = {triple(UP)}",
        'projection = "perspective"',
        f"fov_deg = {fmt(VFOV_DEG)}",
        f"near = {fmt(NEAR)}",
        f"far = {fmt(FAR)}",
        "",
        "[[light]]",
        'type = "ambient"',
        "color = [1.0, 1.0, 1.0]",
        f"intensity = {fmt(AMBIENT)}",
        "",
        "[[light]]",
        'type = "directional"',
        f"direction = {triple(-light_to())}",
        "color = [1.0, 1.0, 1.0]",
        "intensity = 1.0",
    ]
    for name, albedo in zip(names, ALBEDOS):
        a = vec(albedo)
        lines += ["", "[[material]]", f'name = "{name}"', f"ambient = {triple(a)}",
                  f"diffuse = {triple(0.8 * a)}", "specular = [0.5, 0.5, 0.5]", "shininess = 32.0",
                  'shading = "phong"', "double_sided = false"]
    for name in names:
        lines += ["", "[[object]]", f'name = "{name}"', f'material = "{name}"', f'mesh = "{name}.ply"']
    path = os.path.join(out_dir, "scene.toml")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


def write_exr(path, color, depth, ids):
    """An EXR in Lambert's layout (for --self-test)."""
    import OpenEXR
    channels = {"R": color[..., 0].copy(), "G": color[..., 1].copy(), "B": color[..., 2].copy(),
                "depth.Z": depth.astype(np.float32), "object_id.id": ids.astype(np.uint32)}
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, channels).write(path)


def read_exr(path):
    import OpenEXR
    with OpenEXR.File(path, separate_channels=True) as f:
        ch = {k: v.pixels for k, v in f.channels().items()}
    missing = [k for k in ("R", "G", "B", "depth.Z", "object_id.id") if k not in ch]
    if missing:
        raise RuntimeError(f"{path}: missing channels {missing}; has {sorted(ch)}")
    color = np.stack([ch["R"], ch["G"], ch["B"]], -1).astype(np.float32)
    ids = ch["object_id.id"]
    if ids.dtype != np.uint32:
        raise RuntimeError(f"{path}: object_id.id is {ids.dtype}, expected uint32")
    if color.shape[:2] != (H, W):
        raise RuntimeError(f"{path}: size {color.shape[1]}x{color.shape[0]}, expected {W}x{H}")
    return color, ch["depth.Z"].astype(np.float32), ids


def render_lambert(binary, out_dir, meshes):
    scene = write_scene(out_dir, meshes)
    exr = os.path.join(out_dir, "lambert.exr")
    if os.path.exists(exr):
        os.remove(exr)
    cmd = [binary, "render", scene, "-o", exr, "--aov", "depth", "--aov", "object_id", "--quiet"]
    print("Lambert:", " ".join(cmd))
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"lambert render failed (exit {r.returncode}):\n{r.stdout}{r.stderr}")
    return read_exr(exr)


# ---------------------------------------------------------------- comparison
def compare(gl, lam):
    """Prints the figures and returns a list of failed checks."""
    gl_c, gl_z, gl_id = gl
    l_c, l_z, l_id = lam
    failures = []
    n = W * H
    cov_gl = gl_z < 1.0
    cov_l = l_id != NO_ID
    cov_diff = int((cov_gl != cov_l).sum())
    print(f"coverage: GL {int(cov_gl.sum())} px, Lambert {int(cov_l.sum())} px, differ on {cov_diff} px "
          f"({100.0 * cov_diff / n:.4f} %, limit {100 * COVERAGE_MAX_FRACTION:.1f} %)")
    if cov_diff > COVERAGE_MAX_FRACTION * n:
        failures.append("coverage")
    if cov_gl.sum() < 0.2 * n:
        failures.append("scene covers too few pixels for a meaningful check")
    both = cov_gl & cov_l
    dz = np.abs(gl_z.astype(np.float64) - l_z.astype(np.float64))[both]
    dz_max = float(dz.max()) if dz.size else 0.0
    print(f"depth: max |dz| {dz_max:.3e} over {int(both.sum())} px both cover "
          f"(mean {float(dz.mean()) if dz.size else 0.0:.3e}, limit {DEPTH_TOLERANCE:.0e})")
    if dz_max > DEPTH_TOLERANCE:
        ys, xs = np.nonzero(both & (np.abs(gl_z - l_z) > DEPTH_TOLERANCE))
        print(f"  {len(ys)} px exceed it, e.g. (x, y) = {list(zip(xs[:5].tolist(), ys[:5].tolist()))}")
        # In pixels of the local depth slope: an error of ~1/512 px is a sub-pixel snapping
        # difference (depth plane through snapped vs unsnapped vertices) on a steep triangle.
        slope = np.zeros(len(ys))
        for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
            ny, nx = np.clip(ys + dy, 0, H - 1), np.clip(xs + dx, 0, W - 1)
            same = cov_gl[ny, nx] & (gl_id[ny, nx] == gl_id[ys, xs])
            slope = np.maximum(slope, np.where(same, np.abs(gl_z[ny, nx] - gl_z[ys, xs]), 0.0))
        shift = np.abs(gl_z - l_z)[ys, xs] / np.maximum(slope, 1e-12)
        print(f"  there the depth changes by {slope.min():.1e} .. {slope.max():.1e} per px: the error equals a "
              f"shift of {shift.min():.4f} .. {shift.max():.4f} px (1/256 px = 0.0039)")
        failures.append("depth")
    id_agree = float((gl_id == l_id)[both].mean()) if both.any() else 0.0
    per_object = [int((gl_id == i).sum()) for i in range(len(ALBEDOS))]
    print(f"object id: agree on {100 * id_agree:.4f} % of covered px (limit {100 * ID_MIN_AGREEMENT:.1f} %); "
          f"GL px per object {per_object}")
    if id_agree < ID_MIN_AGREEMENT:
        failures.append("object id")
    if min(per_object) < 0.02 * n:
        failures.append("an object is hardly visible: the scene does not test overlap")
    dc = np.abs(np.clip(l_c, 0.0, 1.0) - np.clip(gl_c, 0.0, 1.0)).max(-1)
    ok = float((dc <= COLOR_TOLERANCE).mean())
    print(f"colour: within 2/255 on {100 * ok:.4f} % of px (limit {100 * COLOR_MIN_FRACTION:.1f} %); "
          f"max |dc| {float(dc.max()):.4f} = {255 * float(dc.max()):.2f}/255, "
          f"mean {float(dc.mean()):.2e}, 99th pct {float(np.percentile(dc, 99)):.2e}")
    if ok < COLOR_MIN_FRACTION:
        failures.append("colour")
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap.add_argument("--lambert", default=os.path.join(root, "target", "release", "lambert"),
                    help="the lambert binary (default: target/release/lambert)")
    ap.add_argument("--out", default=os.path.join(root, "target", "gl_check"),
                    help="folder for the scene, meshes and renders (default: target/gl_check)")
    ap.add_argument("--self-test", action="store_true",
                    help="compare GL with itself through an EXR in Lambert's layout")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    meshes = scene_meshes()
    print(f"scene: {W}x{H}, {sum(len(m[2]) for m in meshes)} triangles in {len(meshes)} objects")
    try:
        gl = render_gl(meshes)
        if args.self_test:
            exr = os.path.join(args.out, "gl_as_lambert.exr")
            write_exr(exr, *gl)
            lam = read_exr(exr)
        else:
            lam = render_lambert(args.lambert, args.out, meshes)
    except Exception as e:  # noqa: BLE001 - report any failure to produce the images
        print(f"gl_check: ERROR: {e}", file=sys.stderr)
        return 2
    np.savez_compressed(os.path.join(args.out, "renders.npz"), gl_color=gl[0], gl_depth=gl[1], gl_id=gl[2],
                        lambert_color=lam[0], lambert_depth=lam[1], lambert_id=lam[2])
    failures = compare(gl, lam)
    if failures:
        print(f"gl_check: FAILED ({', '.join(failures)}); renders in {args.out}/renders.npz")
        return 1
    print("gl_check: PASSED" + (" (self-test)" if args.self_test else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
