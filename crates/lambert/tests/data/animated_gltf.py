#!/usr/bin/env python3
"""Writes animated.gltf next to this script: a triangle on node "child" (translation
[0, 0, 1]) under node "parent", with the first animation clip moving them:
parent translation LINEAR keys t = 0, 1, 2 at (0,0,0), (2,0,0), (2,2,0); child rotation STEP
keys t = 0, 1.5 at the identity and 90 degrees about z; child scale CUBICSPLINE keys t = 0, 2
with values 1 and 3 (tangents 9, which the importer must ignore). A second clip (ignored)
exists so the "first clip only" warning shows. tests/motion_blur.rs checks the result."""
import base64, json, math, os, struct

def f32(*v):
    return struct.pack("<%df" % len(v), *v)

parts = [
    ("positions", f32(0, 0, 0, 1, 0, 0, 0, 1, 0)),
    ("indices", struct.pack("<3H", 0, 1, 2) + b"\0\0"),
    ("t_parent", f32(0, 1, 2)),
    ("v_parent", f32(0, 0, 0, 2, 0, 0, 2, 2, 0)),
    ("t_rot", f32(0, 1.5)),
    ("v_rot", f32(0, 0, 0, 1, 0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4))),
    ("t_scale", f32(0, 2)),
    ("v_scale", f32(9, 9, 9, 1, 1, 1, 9, 9, 9, 9, 9, 9, 3, 3, 3, 9, 9, 9)),
]
blob, views = b"", []
for name, data in parts:
    views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
    blob += data
def acc(view, ctype, count, typ, **kw):
    return dict(bufferView=view, componentType=ctype, count=count, type=typ, **kw)
F, U16 = 5126, 5123
accessors = [
    acc(0, F, 3, "VEC3", min=[0, 0, 0], max=[1, 1, 0]),
    acc(1, U16, 3, "SCALAR"),
    acc(2, F, 3, "SCALAR", min=[0], max=[2]),
    acc(3, F, 3, "VEC3"),
    acc(4, F, 2, "SCALAR", min=[0], max=[1.5]),
    acc(5, F, 2, "VEC4"),
    acc(6, F, 2, "SCALAR", min=[0], max=[2]),
    acc(7, F, 6, "VEC3"),
]
doc = {
    "asset": {"version": "2.0", "generator": "lambert tests/data/animated_gltf.py"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [
        {"name": "parent", "children": [1]},
        {"name": "child", "mesh": 0, "translation": [0, 0, 1]},
    ],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "animations": [
        {
            "samplers": [
                {"input": 2, "output": 3, "interpolation": "LINEAR"},
                {"input": 4, "output": 5, "interpolation": "STEP"},
                {"input": 6, "output": 7, "interpolation": "CUBICSPLINE"},
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 0, "path": "translation"}},
                {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
                {"sampler": 2, "target": {"node": 1, "path": "scale"}},
            ],
        },
        {
            "samplers": [{"input": 2, "output": 3}],
            "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}],
        },
    ],
    "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    "bufferViews": views,
    "accessors": accessors,
}
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "animated.gltf")
with open(out, "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
