#!/usr/bin/env python3
"""Embree's acceleration-structure memory on the peers' meshes, for bench_trace.sh.

Embree does not report its BVH size, so this measures the growth of the process's resident
memory (VmRSS) across the first query, which commits the scene (rtcCommitScene builds the BVH),
after the geometry upload. It prints one line per mesh:

  RESULT embree <mesh> commit_rss_bytes <B> bytes_per_tri <B/tri>

Each mesh is measured in a fresh process (memory freed by an earlier scene would be reused and
hide the growth).

Run with the peers' venv:  $PEERS_ROOT/venv/bin/python scripts/embree_memory.py <peers dir> [mesh ...]
"""
import os
import sys

import numpy as np

sys.path.insert(0, sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../../shared/bench/peers"))
import common  # noqa: E402
from embreex import rtcore_scene as rtcs  # noqa: E402
from embreex.mesh_construction import TriangleMesh  # noqa: E402


def rss():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) * 1024
    return 0


for name in sys.argv[2:] or ["sphere_1m"]:
    v, f = common.load_ply(name)
    scene = rtcs.EmbreeScene()
    TriangleMesh(scene, v, f)
    before = rss()
    scene.run(np.zeros((1, 3), np.float32), np.array([[0.0, 0.0, -1.0]], np.float32))
    grown = rss() - before
    print(f"RESULT embree {name} commit_rss_bytes {grown} bytes_per_tri {grown / len(f):.1f}")
    del scene
