#!/usr/bin/env python3
"""The textured rasterization benchmark with Mesa llvmpipe (moderngl, EGL surfaceless), the
peer of `lambert bench --texture` (lambert_bench::textured_benchmark_scene).

The scene of ../shared/bench/peers/bench_gl.py (its camera, meshes, light, FBO, depth test,
timing), with the albedo read from a texture by spherical mapping computed per fragment:

    u = atan2(x, z) / 2pi (wrapped to [0, 1)),  v = 1/2 + asin(y / |p|) / pi
    albedo = texture(u_tex, (u, v)).rgb
    c = 0.1 albedo + 0.8 albedo max(N.L, 0) + 0.5 max(N.H, 0)^32 [N.L > 0]

The texture is 2048x2048 RGBA8 (sRGB, GL_SRGB8_ALPHA8, decoded when sampled, as Lambert
decodes its 8-bit colour textures), with its full MIP chain (glGenerateMipmap),
GL_LINEAR_MIPMAP_LINEAR, no anisotropy. Its texels are those of lambert_bench::bench_texture:
texel (x, y) with row 0 at the top has r = 255x/2047, g = 255y/2047 (integer division),
b = 220 where floor(x/128) + floor(y/128) is odd, else 30, a = 255. Lambert's v = 0 is the
image's bottom row and GL's t = 0 the first row uploaded, so the rows are uploaded bottom
first.

    $PEERS_ROOT/venv/bin/python scripts/bench_gl_textured.py [--frames 10] [--meshes sphere_1m,sphere_20k]

prints `RESULT gl lpdefault <mesh> textured[_cullback] best_ms .. median_ms ..` lines (read by
scripts/bench_raster.sh) and, with --save DIR, the frames as PNG.
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

PEERS = os.environ.get("PEERS_DIR") or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared",
                                                    "bench", "peers")
sys.path.insert(0, os.path.abspath(PEERS))
import bench_gl  # noqa: E402  (the peers' matrices and conventions)
import common  # noqa: E402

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
uniform sampler2D u_tex;
in vec3 v_pos;
in vec3 v_nrm;
out vec4 f_color;
const float PI = 3.14159265358979;
void main() {
    vec3 N = normalize(v_nrm);
    vec3 L = u_L;
    float ndl = max(dot(N, L), 0.0);
    float th = atan(v_pos.x, v_pos.z);
    float u = (th < 0.0 ? th + 2.0 * PI : th) / (2.0 * PI);
    float v = 0.5 + asin(clamp(v_pos.y / length(v_pos), -1.0, 1.0)) / PI;
    vec3 albedo = texture(u_tex, vec2(u, v)).rgb;
    vec3 V = normalize(u_eye - v_pos);
    vec3 H = normalize(L + V);
    float spec = (ndl > 0.0) ? pow(max(dot(N, H), 0.0), 32.0) : 0.0;
    vec3 c = 0.1 * albedo + 0.8 * albedo * ndl + vec3(0.5 * spec);
    f_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
"""

SIZE = 2048
GL_SRGB8_ALPHA8 = 0x8C43


def bench_texture():
    """lambert_bench::bench_texture's texels, row 0 at the top."""
    x = np.arange(SIZE, dtype=np.int64)[None, :].repeat(SIZE, 0)
    y = np.arange(SIZE, dtype=np.int64)[:, None].repeat(SIZE, 1)
    t = np.empty((SIZE, SIZE, 4), np.uint8)
    t[..., 0] = 255 * x // (SIZE - 1)
    t[..., 1] = 255 * y // (SIZE - 1)
    t[..., 2] = np.where(((x >> 7) + (y >> 7)) % 2 == 1, 220, 30)
    t[..., 3] = 255
    return t


def main():
    import moderngl

    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--meshes", default="sphere_1m,sphere_20k")
    ap.add_argument("--save", default="", help="folder for the last frame of each run (PNG)")
    args = ap.parse_args()

    ctx = moderngl.create_standalone_context(backend="egl")
    info = ctx.info
    assert "llvmpipe" in info["GL_RENDERER"], info["GL_RENDERER"]
    lp = "lp" + os.environ.get("LP_NUM_THREADS", "default")
    print(f"INFO GL_RENDERER '{info['GL_RENDERER']}' LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', '(unset)')}")
    W, H = common.W, common.H
    prog = ctx.program(vertex_shader=VS, fragment_shader=FS)
    view = bench_gl.look_at(common.EYE, common.TARGET, common.UP)
    proj = bench_gl.perspective(common.VFOV_DEG, W / H, 0.1, 10.0)
    prog["u_mvp"].write(bench_gl.gl_mat(proj @ view))
    L = -common.LIGHT_DIR / np.linalg.norm(common.LIGHT_DIR)
    prog["u_eye"].value = tuple(map(float, common.EYE))
    prog["u_L"].value = tuple(map(float, L))
    prog["u_tex"].value = 0

    texels = np.ascontiguousarray(bench_texture()[::-1])  # bottom row first: GL's t = 0
    try:
        tex = ctx.texture((SIZE, SIZE), 4, texels.tobytes(), internal_format=GL_SRGB8_ALPHA8)
        fmt = "SRGB8_ALPHA8"
    except TypeError:  # a moderngl without internal_format
        tex = ctx.texture((SIZE, SIZE), 4, texels.tobytes())
        fmt = "RGBA8 (no sRGB decode)"
    tex.build_mipmaps()
    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    tex.anisotropy = 1.0
    tex.repeat_x = tex.repeat_y = True
    print(f"INFO texture {SIZE}x{SIZE} {fmt}, full MIP chain, LINEAR_MIPMAP_LINEAR")

    rb = ctx.renderbuffer((W, H), 4)
    drb = ctx.depth_renderbuffer((W, H))
    fbo = ctx.framebuffer(color_attachments=[rb], depth_attachment=drb)
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.depth_func = "<"
    for name in args.meshes.split(","):
        v, n, f = common.load_ply(name, with_normals=True)
        vbo = ctx.buffer(np.concatenate([v, n], 1).astype("f4").tobytes())
        ibo = ctx.buffer(f.astype("u4").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_nrm")], index_buffer=ibo, index_element_size=4)

        def frame():
            fbo.use()
            ctx.viewport = (0, 0, W, H)
            fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
            tex.use(location=0)
            vao.render(moderngl.TRIANGLES)

        for cname, cull in (("textured", False), ("textured_cullback", True)):
            if cull:
                ctx.enable(moderngl.CULL_FACE)
                ctx.front_face = "ccw"
                ctx.cull_face = "back"
            else:
                ctx.disable(moderngl.CULL_FACE)
            for _ in range(5):
                frame()
                ctx.finish()
            walls = []
            for _ in range(args.frames):
                t0 = time.perf_counter()
                frame()
                ctx.finish()
                walls.append(time.perf_counter() - t0)
            print(f"RESULT gl {lp} {name} {cname} best_ms {1e3 * min(walls):.2f} "
                  f"median_ms {1e3 * statistics.median(walls):.2f} tris {len(f)}")
            if args.save:
                from PIL import Image
                os.makedirs(args.save, exist_ok=True)
                img = np.frombuffer(fbo.read(components=4, dtype="f1"), np.uint8).reshape(H, W, 4)[::-1]
                p = os.path.join(args.save, f"gl_{name}_{cname}.png")
                Image.fromarray(np.ascontiguousarray(img[..., :3])).save(p)
                print(f"OUTPUT {p}")
            sys.stdout.flush()
        ctx.disable(moderngl.CULL_FACE)
        vao.release()
        vbo.release()
        ibo.release()


if __name__ == "__main__":
    main()
