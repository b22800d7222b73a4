#!/usr/bin/env python3
"""Writes scenes/assets/gltf/lantern/lantern.gltf: Lambert's own glTF sample with a base
colour, a tangent-space normal and an emissive texture (the shared assets have no glTF with
an emissive texture). Deterministic: the same bytes every run. Needs only numpy.

A unit cube of 24 vertices (4 per face, each face the whole texture), built of bricks:
- baseColorTexture (256², sRGB): red-brown bricks with a per-brick shade, grey mortar;
- normalTexture (256², linear): the bricks' bevels, tangent space (+z out of the surface,
  +y towards the image's top, glTF's convention), encoded (n + 1)/2;
- emissiveTexture (256², sRGB): four bricks glow amber, the rest is black; emissiveFactor 1.
Metallic 0, roughness 0.7. Licence: CC0-1.0 (made for Lambert).

    python3 scripts/make_lantern_gltf.py      # rewrites the folder's files
"""
import json
import os
import struct
import zlib

import numpy as np

N = 256
BRICK_W, BRICK_H, MORTAR = 64, 32, 4
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "assets", "gltf", "lantern")


def png(path, rgb):
    """A minimal 8-bit RGB PNG writer (no dependencies, fixed zlib level: reproducible)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].astype(np.uint8).tobytes() for y in range(h))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(data)


def bricks():
    y, x = np.mgrid[0:N, 0:N].astype(np.float64)
    row = (y // BRICK_H).astype(int)
    xs = x + (row % 2) * (BRICK_W // 2)  # every other row offset by half a brick
    col = (xs // BRICK_W).astype(int) % (N // BRICK_W)
    fx, fy = xs % BRICK_W, y % BRICK_H
    # Distance to the brick's edge (mortar where it is under MORTAR / 2).
    dx = np.minimum(fx, BRICK_W - fx)
    dy = np.minimum(fy, BRICK_H - fy)
    edge = np.minimum(dx, dy)
    mortar = edge < MORTAR / 2
    rng = np.random.default_rng(7)
    shade = rng.uniform(0.75, 1.1, size=(N // BRICK_H, N // BRICK_W))[row, col]
    grain = rng.uniform(0.92, 1.0, size=(N, N))
    base = np.stack([0.62 * shade, 0.26 * shade, 0.18 * shade], -1) * grain[..., None]
    base[mortar] = [0.55, 0.54, 0.5]
    # Bevel: within BEVEL texels of the edge the surface tilts away from the brick's centre.
    bevel = 6.0
    t = np.clip((bevel - (edge - MORTAR / 2)) / bevel, 0, 1) * ~mortar
    gx = np.where(dx < dy, np.where(fx < BRICK_W / 2, -1.0, 1.0), 0.0)
    gy = np.where(dy <= dx, np.where(fy < BRICK_H / 2, 1.0, -1.0), 0.0)  # image y down = tangent -y
    n = np.stack([gx * 0.6 * t, gy * 0.6 * t, np.ones_like(t)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    glow = np.zeros((N, N, 3))
    for r, c in [(1, 1), (2, 2), (5, 0), (6, 3)]:
        lit = (row == r) & (col == c) & ~mortar
        glow[lit] = [1.0, 0.62, 0.2]
    return base, n, glow


def srgb8(linear):
    c = np.clip(linear, 0, 1)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    return np.round(s * 255).astype(np.uint8)


def cube():
    pos, nrm, uv, idx = [], [], [], []
    # (normal, u axis, v axis): each face seen from outside, u right, v up.
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for n, u, v in faces:
        n, u, v = map(np.array, (n, u, v))
        base = len(pos)
        for (a, b) in [(-1, -1), (1, -1), (1, 1), (-1, 1)]:
            pos.append(0.5 * (n + a * u + b * v))
            nrm.append(n)
            uv.append(((a + 1) / 2, 1 - (b + 1) / 2))  # glTF: v = 0 at the image's top
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return (np.array(pos, "f4"), np.array(nrm, "f4"), np.array(uv, "f4"), np.array(idx, "u2"))


def main():
    os.makedirs(OUT, exist_ok=True)
    base, n, glow = bricks()
    png(os.path.join(OUT, "lantern_baseColor.png"), srgb8(base))
    png(os.path.join(OUT, "lantern_normal.png"), np.round((n + 1) / 2 * 255).astype(np.uint8))
    png(os.path.join(OUT, "lantern_emissive.png"), srgb8(glow))
    pos, nrm, uv, idx = cube()
    blobs = [pos.tobytes(), nrm.tobytes(), uv.tobytes(), idx.tobytes()]
    offsets, buf = [], b""
    for b in blobs:
        offsets.append(len(buf))
        buf += b + b"\x00" * ((4 - len(b) % 4) % 4)
    with open(os.path.join(OUT, "lantern.bin"), "wb") as f:
        f.write(buf)
    views = [{"buffer": 0, "byteOffset": o, "byteLength": len(b)} for o, b in zip(offsets, blobs)]
    views[3]["target"] = 34963
    for v in views[:3]:
        v["target"] = 34962
    doc = {
        "asset": {"version": "2.0", "generator": "Lambert scripts/make_lantern_gltf.py",
                  "copyright": "CC0-1.0, made for Lambert"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "lantern", "mesh": 0}],
        "meshes": [{"name": "brick cube", "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
        "materials": [{
            "name": "glowing bricks",
            "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0,
                                     "roughnessFactor": 0.7},
            "normalTexture": {"index": 1, "scale": 1.0},
            "emissiveTexture": {"index": 2},
            "emissiveFactor": [1.0, 1.0, 1.0],
        }],
        "textures": [{"source": i, "sampler": 0} for i in range(3)],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": [{"uri": "lantern_baseColor.png"}, {"uri": "lantern_normal.png"},
                   {"uri": "lantern_emissive.png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": pos.min(0).tolist(), "max": pos.max(0).tolist()},
            {"bufferView": 1, "componentType": 5126, "count": len(nrm), "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": len(uv), "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
        ],
        "bufferViews": views,
        "buffers": [{"uri": "lantern.bin", "byteLength": len(buf)}],
    }
    with open(os.path.join(OUT, "lantern.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
