#!/usr/bin/env python3
"""Writes the fuzz seed corpora fuzz/seeds/<target>/ from the repository's assets and tests.

    python3 fuzz/make_seeds.py        (from the repository root; ImageMagick's `convert`
                                       makes the JPEG and HDR texture seeds)

The seeds are committed; rerun this only to change them. Each seed is small (a few KB) so
that libFuzzer's mutations stay fast. Inputs follow the harness's conventions
(crates/lambert-fuzz/src/lib.rs): an `obj` input is scene.obj, a line `#MTL`, then
scene.mtl, beside tex.png; a `scene` input sits beside tri.obj and tex.png; a `settings` input is one
key=value per line.
"""
import base64, glob, gzip, json, os, re, shutil, struct, subprocess, tempfile, zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEEDS = os.path.join(ROOT, "fuzz", "seeds")
CONVERT = shutil.which("convert", path="/usr/bin:/usr/local/bin") or "convert"
SEP = b"\n#MTL\n"


def rd(rel):
    with open(os.path.join(ROOT, rel), "rb") as f:
        return f.read()


def out(target, name, data):
    d = os.path.join(SEEDS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# ---------------------------------------------------------------- obj
def obj_seeds():
    cu_obj = rd("scenes/assets/scenes/cornell-box/cornell-units/cornell_box.obj")
    cu_mtl = rd("scenes/assets/scenes/cornell-box/cornell-units/cornell_box.mtl")
    cu_obj = re.sub(rb"mtllib \S+", b"mtllib scene.mtl", cu_obj)
    out("obj", "cornell_units", cu_obj.rstrip(b"\n") + SEP + cu_mtl)
    mg_obj = rd("scenes/assets/scenes/cornell-box/mcguire/CornellBox-Original.obj")
    mg_mtl = rd("scenes/assets/scenes/cornell-box/mcguire/CornellBox-Original.mtl")
    mg_obj = re.sub(rb"mtllib \S+", b"mtllib scene.mtl", mg_obj)
    out("obj", "cornell_mcguire", mg_obj.rstrip(b"\n") + SEP + mg_mtl)
    for p in sorted(glob.glob(os.path.join(ROOT, "crates/lambert/tests/data/bad/*.obj"))):
        data = open(p, "rb").read()
        if data:
            out("obj", "bad_" + os.path.basename(p)[:-4], data)
    out("obj", "tri", rd("crates/lambert/tests/data/scenes/tri.obj"))
    # The teapot's first vertices with faces that name only them.
    lines = rd("scenes/assets/meshes/utah-teapot/teapot.obj").decode().splitlines()
    verts = [l for l in lines if l.startswith("v ")][:60]
    faces = []
    for l in lines:
        if l.startswith("f "):
            idx = [int(t.split("/")[0]) for t in l.split()[1:]]
            if max(idx) <= 60:
                faces.append(l)
    out("obj", "teapot_part", "\n".join(verts + faces[:80]) + "\n")
    # Every statement the parser knows: uv, normals, colours, w, negative indices,
    # groups, objects, materials, texture options, lines and points.
    full = """mtllib scene.mtl
o quad
v -1 -1 0
v 1 -1 0
v 1 1 0 1.0
v -1 1 0 0.5 0.25 0.75
vt 0 0
vt 1 0
vt 1 1 0
vt 0
vn 0 0 1
g front
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
g back
usemtl tex
f -1//-1 -2//-1 -3//-1
f -4/-4 -3/-3 -2/-2
s 1
l 1 2
p 3
usemtl nothing_defined
f 1 2 3
#MTL
newmtl red
Ka 0.1 0 0
Kd 0.8 0.1 0.1
Ks 0.5 0.5 0.5
Ns 64
Ke 0 0 0
d 0.9
Ni 1.45
illum 2
newmtl tex
Kd 1 1 1
Tr 0.2
map_Kd -clamp on -s 1 1 1 -o 0 0 0 tex.png
map_Ks tex.png
map_Ke -bm 1 tex.png
map_Bump -bm 0.5 tex.png
bump tex.png
norm tex.png
"""
    out("obj", "every_statement", full)
    out("obj", "negative_and_nested", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf -4 -3 -2\nf -1 -2 -3 -4\no a\ng b c\nf 1 2 4\n")
    out("obj", "degenerate", "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\nv 1e30 0 0\nv 0 1e30 0\nv 0 0 1e-30\nf 4 5 6\n")
    out("obj", "usemtl_no_lib", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl plain\nf 1 2 3\n")


# ---------------------------------------------------------------- ply
def ply_small_bunny(nv=40):
    """The bunny's first `nv` vertices and the faces that name only them."""
    text = rd("scenes/assets/meshes/stanford-bunny/bun_zipper_res4.ply").decode()
    head, body = text.split("end_header\n", 1)
    rows = body.splitlines()
    nverts = int(re.search(r"element vertex (\d+)", head).group(1))
    verts = rows[:nverts][:nv]
    faces = [r for r in rows[nverts:] if all(int(i) < nv for i in r.split()[1:])]
    head = re.sub(r"element vertex \d+", f"element vertex {len(verts)}", head)
    head = re.sub(r"element face \d+", f"element face {len(faces)}", head)
    return head + "end_header\n" + "\n".join(verts + faces) + "\n"


def ply_binary(fmt, props, verts, faces, list_t="B", index_t="i"):
    """A binary PLY. props: [(name, ply type, struct code)]; verts: rows of values."""
    names = {"b": "char", "B": "uchar", "h": "short", "H": "ushort", "i": "int", "I": "uint", "f": "float", "d": "double"}
    e = "<" if fmt == "binary_little_endian" else ">"
    h = f"ply\nformat {fmt} 1.0\ncomment made by fuzz/make_seeds.py\nelement vertex {len(verts)}\n"
    for n, t, _ in props:
        h += f"property {t} {n}\n"
    h += f"element face {len(faces)}\nproperty list {names[list_t]} {names[index_t]} vertex_indices\nend_header\n"
    b = h.encode()
    for v in verts:
        for (n, t, c), x in zip(props, v):
            b += struct.pack(e + c, x)
    for f in faces:
        b += struct.pack(e + list_t, len(f)) + b"".join(struct.pack(e + index_t, i) for i in f)
    return b


def ply_seeds():
    seeds = {}
    seeds["bunny_part_ascii"] = ply_small_bunny().encode()
    for p in sorted(glob.glob(os.path.join(ROOT, "crates/lambert/tests/data/bad/*.ply"))):
        data = open(p, "rb").read()
        if data:
            seeds["bad_" + os.path.basename(p)[:-4]] = data
    quad = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
    xyz = [("x", "float", "f"), ("y", "float", "f"), ("z", "float", "f")]
    seeds["quad_le"] = ply_binary("binary_little_endian", xyz, quad, [[0, 1, 2, 3]])
    seeds["quad_be_ushort"] = ply_binary("binary_big_endian", xyz, quad, [[0, 1, 2], [0, 2, 3]], "B", "H")
    rich = xyz + [("nx", "float", "f"), ("ny", "float", "f"), ("nz", "float", "f"),
                  ("red", "uchar", "B"), ("green", "uchar", "B"), ("blue", "uchar", "B"),
                  ("s", "double", "d"), ("t", "double", "d"), ("confidence", "short", "h")]
    rows = [q + (0, 0, 1, 255, 128 * i % 256, 7, i % 2, i // 2, -i) for i, q in enumerate(quad)]
    seeds["quad_le_normals_colors_uv"] = ply_binary("binary_little_endian", rich, rows, [[0, 1, 2, 3]], "B", "I")
    seeds["quad_be_normals_colors_uv"] = ply_binary("binary_big_endian", rich, rows, [[0, 1, 2, 3]], "H", "i")
    seeds["quad_ascii_uv"] = (
        "ply\nformat ascii 1.0\ncomment uv and colours\nobj_info made by hand\nelement vertex 4\n"
        "property float32 x\nproperty float32 y\nproperty float32 z\nproperty float u\nproperty float v\n"
        "property uint8 red\nproperty uint8 green\nproperty uint8 blue\nelement face 1\n"
        "property list uint8 int32 vertex_index\nelement extra 1\nproperty int16 n\nend_header\n"
        "-1 -1 0 0 0 255 0 0\n1 -1 0 1 0 0 255 0\n1 1 0 1 1 0 0 255\n-1 1 0 0 1 9 9 9\n4 0 1 2 3\n5\n"
    ).encode()
    seeds["points_only"] = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\nend_header\n0 0 0\n1 1 1\n"
    for name, data in seeds.items():
        out("ply", name, data)
        out("ply_gz", name, gzip.compress(data, mtime=0))
    # Two gzip members (MultiGzDecoder reads both) and a stored (level 0) stream.
    half = len(seeds["bunny_part_ascii"]) // 2
    out("ply_gz", "two_members", gzip.compress(seeds["bunny_part_ascii"][:half], mtime=0)
        + gzip.compress(seeds["bunny_part_ascii"][half:], mtime=0))
    out("ply_gz", "stored", gzip.compress(seeds["quad_le"], compresslevel=0, mtime=0))


# ---------------------------------------------------------------- glTF, GLB
def embed(gltf_rel):
    """A glTF with every external buffer and image turned into a data: URI."""
    base = os.path.dirname(os.path.join(ROOT, gltf_rel))
    d = json.loads(rd(gltf_rel))
    for b in d.get("buffers", []):
        if "uri" in b and not b["uri"].startswith("data:"):
            data = open(os.path.join(base, b["uri"]), "rb").read()
            b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    for im in d.get("images", []):
        if "uri" in im and not im["uri"].startswith("data:"):
            data = open(os.path.join(base, im["uri"]), "rb").read()
            im["uri"] = "data:image/png;base64," + base64.b64encode(data).decode()
    return d


def to_glb(d):
    """GLB from a glTF dict with data: URIs: buffer 0 becomes the BIN chunk, images become
    buffer views."""
    d = json.loads(json.dumps(d))
    bin_ = b""
    if d.get("buffers"):
        uri = d["buffers"][0].pop("uri")
        bin_ = base64.b64decode(uri.split(",", 1)[1])
    for im in d.get("images", []):
        if im.get("uri", "").startswith("data:"):
            data = base64.b64decode(im.pop("uri").split(",", 1)[1])
            while len(bin_) % 4:
                bin_ += b"\0"
            d.setdefault("bufferViews", []).append({"buffer": 0, "byteOffset": len(bin_), "byteLength": len(data)})
            im["bufferView"] = len(d["bufferViews"]) - 1
            im["mimeType"] = "image/png"
            bin_ += data
    if d.get("buffers"):
        while len(bin_) % 4:
            bin_ += b"\0"
        d["buffers"][0]["byteLength"] = len(bin_)
    js = json.dumps(d, separators=(",", ":")).encode()
    while len(js) % 4:
        js += b" "
    chunks = struct.pack("<I4s", len(js), b"JSON") + js
    if bin_:
        chunks += struct.pack("<I4s", len(bin_), b"BIN\0") + bin_
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def b64(data):
    return base64.b64encode(data).decode()


def textured_quad():
    """A quad with uv, normals, a material using a tiny PNG for every texture slot, a
    camera and the three punctual lights; a sampler with non-default wrap modes."""
    pos = struct.pack("<12f", -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0)
    nrm = struct.pack("<12f", *([0, 0, 1] * 4))
    uv = struct.pack("<8f", 0, 1, 1, 1, 1, 0, 0, 0)
    idx = struct.pack("<6H", 0, 1, 2, 0, 2, 3) + b"\0\0"
    buf = pos + nrm + uv + idx
    png = rd("crates/lambert/tests/data/scenes/checker2.png")
    return {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "directional", "color": [1, 1, 1], "intensity": 2},
            {"type": "point", "intensity": 5, "range": 10},
            {"type": "spot", "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.5}}]}},
        "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + b64(buf)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 96, "byteStride": 12, "target": 34962},
            {"buffer": 0, "byteOffset": 96, "byteLength": 32, "target": 34962},
            {"buffer": 0, "byteOffset": 128, "byteLength": 12, "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
            {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
        "images": [{"uri": "data:image/png;base64," + b64(png)}],
        "samplers": [{"wrapS": 33071, "wrapT": 33648, "magFilter": 9728}],
        "textures": [{"source": 0, "sampler": 0}],
        "materials": [{"name": "checker", "doubleSided": True,
                       "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.5, 1], "baseColorTexture": {"index": 0},
                                                "metallicFactor": 0.2, "roughnessFactor": 0.7,
                                                "metallicRoughnessTexture": {"index": 0}},
                       "normalTexture": {"index": 0, "scale": 1}, "emissiveTexture": {"index": 0},
                       "emissiveFactor": [0.1, 0.1, 0.1], "alphaMode": "BLEND"}],
        "meshes": [{"name": "quad", "primitives": [
            {"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0, "mode": 4}]}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100, "aspectRatio": 1.33}},
                    {"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 2, "znear": 0.1, "zfar": 50}}],
        "nodes": [
            {"name": "quad", "mesh": 0, "children": [1], "rotation": [0, 0, 0.3826834, 0.9238795]},
            {"name": "copy", "mesh": 0, "translation": [0, 0, -1], "scale": [2, 2, 2]},
            {"name": "cam", "camera": 0, "translation": [0, 0, 4]},
            {"name": "ortho", "camera": 1, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1]},
            {"name": "sun", "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "lamp", "translation": [1, 1, 1], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "spot", "translation": [0, 2, 2], "extensions": {"KHR_lights_punctual": {"light": 2}}}],
        "scenes": [{"nodes": [0, 2, 3, 4, 5, 6]}],
        "scene": 0,
    }


def sparse_and_strips():
    """Sparse accessor, a triangle strip and fan, vertex colours, byte indices."""
    pos = struct.pack("<15f", 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0)
    col = struct.pack("<20B", *([255, 0, 0, 255] * 5))
    idx = struct.pack("<5B", 0, 1, 2, 3, 4) + b"\0\0\0"
    sp_idx = struct.pack("<2H", 1, 3)
    sp_val = struct.pack("<6f", 1, 0, 0.5, 1, 1, 0.5)
    buf = pos + col + idx + sp_idx + sp_val
    o = [0, 60, 80, 88, 92]
    return {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + b64(buf)}],
        "bufferViews": [{"buffer": 0, "byteOffset": o[0], "byteLength": 60},
                        {"buffer": 0, "byteOffset": o[1], "byteLength": 20},
                        {"buffer": 0, "byteOffset": o[2], "byteLength": 5},
                        {"buffer": 0, "byteOffset": o[3], "byteLength": 4},
                        {"buffer": 0, "byteOffset": o[4], "byteLength": 24}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0.5]},
            {"bufferView": 1, "componentType": 5121, "normalized": True, "count": 5, "type": "VEC4"},
            {"bufferView": 2, "componentType": 5121, "count": 5, "type": "SCALAR"},
            {"componentType": 5126, "count": 5, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0.5],
             "sparse": {"count": 2, "indices": {"bufferView": 3, "componentType": 5123},
                        "values": {"bufferView": 4}}}],
        "meshes": [{"primitives": [
            {"attributes": {"POSITION": 0, "COLOR_0": 1}, "indices": 2, "mode": 5},
            {"attributes": {"POSITION": 3}, "indices": 2, "mode": 6},
            {"attributes": {"POSITION": 0}, "mode": 0}]}],
        "nodes": [{"mesh": 0, "children": [1]}, {"mesh": 0, "translation": [3, 0, 0]}],
        "scenes": [{"nodes": [0]}],
    }


def gltf_seeds():
    embedded = {
        "box": embed("scenes/assets/gltf/box/glTF/Box.gltf"),
        "box_vertex_colors": embed("scenes/assets/gltf/box-vertex-colors/glTF/BoxVertexColors.gltf"),
        "cameras": embed("scenes/assets/gltf/cameras/glTF/Cameras.gltf"),
        "lights_point": embed("scenes/assets/gltf/lights-punctual/Point/LightsPoint.gltf"),
        "lights_spot": embed("scenes/assets/gltf/lights-punctual/Spot/LightsSpot.gltf"),
        "textured_quad": textured_quad(),
        "sparse_and_strips": sparse_and_strips(),
    }
    for name, d in embedded.items():
        out("gltf", name, json.dumps(d, separators=(",", ":")))
        out("glb", name, to_glb(d))
    for p in sorted(glob.glob(os.path.join(ROOT, "crates/lambert/tests/data/bad/*.gltf"))):
        data = open(p, "rb").read()
        if data:
            out("gltf", "bad_" + os.path.basename(p)[:-5], data)
    out("glb", "asset_box", rd("scenes/assets/gltf/box/glTF-Binary/Box.glb"))
    out("glb", "asset_box_vertex_colors", rd("scenes/assets/gltf/box-vertex-colors/glTF-Binary/BoxVertexColors.glb"))


# ---------------------------------------------------------------- scene files
def scene_seeds():
    for p in sorted(glob.glob(os.path.join(ROOT, "scenes/*.toml")) + glob.glob(os.path.join(ROOT, "crates/lambert/tests/data/scenes/*.toml"))):
        text = open(p).read()
        text = re.sub(r'mesh = "[^"]*"', 'mesh = "tri.obj"', text)
        text = re.sub(r'(_texture = )"[^"]*"', r'\1"tex.png"', text)
        if len(text.encode()) <= 8192:
            out("scene", os.path.basename(p)[:-5], text)


# ---------------------------------------------------------------- textures
def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(w, h, color_type, depth, rows, interlace=0, palette=None, extra=b""):
    ihdr = struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, interlace)
    raw = b"".join(b"\0" + r for r in rows)
    c = png_chunk(b"IHDR", ihdr) + extra
    if palette:
        c += png_chunk(b"PLTE", palette)
    c += png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b"")
    return b"\x89PNG\r\n\x1a\n" + c


def texture_seeds():
    checker = rd("crates/lambert/tests/data/scenes/checker2.png")
    out("texture", "checker2.png", checker)
    w = h = 4
    out("texture", "gray8.png", png(w, h, 0, 8, [bytes(range(y * 16, y * 16 + 4)) for y in range(h)]))
    out("texture", "gray_alpha8.png", png(w, h, 4, 8, [bytes([y * 40, 200] * w) for y in range(h)]))
    out("texture", "rgb8.png", png(w, h, 2, 8, [bytes([255, y * 60, 0] * w) for y in range(h)]))
    out("texture", "rgba8.png", png(w, h, 6, 8, [bytes([0, 255, y * 60, 128] * w) for y in range(h)]))
    out("texture", "rgb16.png", png(w, h, 2, 16, [struct.pack(">12H", *([65535, y * 9000, 3] * w)) for y in range(h)]))
    out("texture", "rgba16.png", png(w, h, 6, 16, [struct.pack(">16H", *([1, 2, 60000, 30000] * w)) for y in range(h)]))
    out("texture", "gray16.png", png(w, h, 0, 16, [struct.pack(">4H", *([y * 16000] * w)) for y in range(h)]))
    out("texture", "palette4.png", png(w, h, 3, 4, [bytes([0x01, 0x23]) for _ in range(h)], palette=bytes(range(48))))
    out("texture", "gray1.png", png(8, 2, 0, 1, [b"\xaa", b"\x55"]))
    out("texture", "trns_gamma.png", png(w, h, 2, 8, [bytes([1, 2, 3] * w) for _ in range(h)],
                                         extra=png_chunk(b"gAMA", struct.pack(">I", 45455)) + png_chunk(b"tRNS", b"\0\1\0\2\0\3")))
    src = os.path.join(ROOT, "scenes/assets/meshes/spot/spot_texture.png")
    with tempfile.TemporaryDirectory() as t:
        for name, args in [("spot8.jpg", ["-resize", "8x8!", "-quality", "80"]),
                           ("spot8_progressive.jpg", ["-resize", "8x8!", "-interlace", "JPEG"]),
                           ("spot8_gray.jpg", ["-resize", "8x8!", "-colorspace", "Gray"]),
                           ("spot8_420.jpg", ["-resize", "16x16!", "-sampling-factor", "4:2:0"]),
                           ("spot4.hdr", ["-resize", "4x4!"]),
                           ("spot8.png", ["-resize", "8x8!"]),
                           ("spot8_interlaced.png", ["-resize", "8x8!", "-interlace", "PNG"])]:
            dst = os.path.join(t, name)
            subprocess.run([CONVERT, src, *args, "-strip", dst], check=True)
            out("texture", name, open(dst, "rb").read())


# ---------------------------------------------------------------- settings
def settings_seeds():
    out("settings", "defaults", "renderer=\"raster\"\nwidth=640\nheight=480\nspp=1\nseed=0\nthreads=0\ncamera=0\n")
    out("settings", "raster_all", "shading=\"gouraud\"\nspecular=\"phong\"\ncull_backfaces=true\ndepth_format=\"fixed24\"\n"
        "depth_bias_factor=1.5\ndepth_bias_units=-2\nreversed_z=false\nvisibility=\"painter\"\npainter_key=\"centroid\"\n"
        "painter_check=false\nvisibility=\"bsp\"\nbsp_partition=\"first-polygon\"\nbsp_candidates=1024\n")
    out("settings", "trace_all", "renderer=\"raytrace\"\naccel=\"grid\"\nmax_depth=64\nfresnel=false\nbounding_volume=\"kdop\"\n"
        "sample_pattern=\"stratified\"\nspp=64\n")
    out("settings", "output", "exposure=-1.5\ntonemap=\"aces\"\naovs=[\"depth\", \"z_eye\", \"distance\", \"normal_world\", "
        "\"normal_camera\", \"albedo\", \"object_id\", \"material_id\", \"primitive_id\", \"overdraw\", \"depth_precision\", "
        "\"traversal_cost\"]\n")
    out("settings", "bad_values", "widht=3\nwidth=0\nwidth=32768\nheight=32768\nspp=65\nseed=18446744073709551615\n"
        "threads=-1\nreversed_z=true\ndepth_format=\"fixed24\"\nmax_depth=1e99\nexposure=nan\naovs=\"depth\"\n=1\nnoequals\n")
    out("settings", "bare_words", "renderer=raytrace\nvisibility=bsp\ntonemap=reinhard\nspp = 4 \nwidth=1_000\nseed=0x10\n")


if __name__ == "__main__":
    if os.path.isdir(SEEDS):
        shutil.rmtree(SEEDS)
    obj_seeds(); ply_seeds(); gltf_seeds(); scene_seeds(); texture_seeds(); settings_seeds()
    for t in sorted(os.listdir(SEEDS)):
        files = os.listdir(os.path.join(SEEDS, t))
        size = max(os.path.getsize(os.path.join(SEEDS, t, f)) for f in files)
        print(f"{t}: {len(files)} seeds, largest {size} bytes")
