#!/usr/bin/env python3
"""Renders the reference of the path tracer's Cornell test: Mitsuba 3's own cornell_box()
(the scene of scenes/cornell_mitsuba.toml) at 128 x 128 with 'path' max_depth 8 (Lambert's
max_depth 6), a box reconstruction filter, 16384 spp (independent sampler, 64 passes of 256
spp with distinct seeds, averaged), written as a float32 little-endian RGB array with a
small header to crates/lambert/tests/data/cornell/mitsuba_ref_128.f32:
'LMBREF1\\n' then width, height (u32) then width*height*3 float32, rows top to bottom.

Needs mitsuba (pip install mitsuba; the peers' venv has it):
    ~/.cache/lambert-peers/venv/bin/python scripts/make_cornell_reference.py
"""
import os
import struct
import sys

import mitsuba as mi
import numpy as np

SIZE = 128
PASSES = int(os.environ.get("PASSES", 64))
SPP = 256

mi.set_variant("llvm_ad_rgb")
d = mi.cornell_box()
d["sensor"]["film"]["width"] = SIZE
d["sensor"]["film"]["height"] = SIZE
d["sensor"]["film"]["rfilter"] = {"type": "box"}
d["sensor"]["sampler"] = {"type": "independent", "sample_count": SPP}
d["integrator"] = {"type": "path", "max_depth": 8}
scene = mi.load_dict(d)
acc = np.zeros((SIZE, SIZE, 3), np.float64)
for k in range(PASSES):
    img = np.array(mi.render(scene, seed=1000 + k, spp=SPP))[:, :, :3]
    acc += img
    print(f"pass {k + 1}/{PASSES}", file=sys.stderr, flush=True)
acc /= PASSES
here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "..", "crates", "lambert", "tests", "data", "cornell", "mitsuba_ref_128.f32")
with open(out, "wb") as fh:
    fh.write(b"LMBREF1\n" + struct.pack("<II", SIZE, SIZE))
    fh.write(acc.astype("<f4").tobytes())
print(f"wrote {out}: mean {acc.mean(axis=(0, 1))}, {mi.__version__}")
