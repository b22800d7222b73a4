"""The cost of rendering on Ray on one machine, and a projection to N machines.

    target/py-venv/bin/python crates/lambert-py/bench/ray_overhead.py [--renderer raytrace]
        [--tiles 4x4] [--width 1920 --height 1080] [--rounds 5]

Renders the showcase locally (all cores, one process) and through lambert.distributed on a
local Ray with as many CPUs as the machine (one thread per task), best of ``--rounds``
each, alternating; then reports the ratio, the per-tile cost, the bytes moved, and the
projected time on N nodes of this machine's speed:

    T(N) = t_scene + ceil(tiles / (N · cores)) · t_tile + (B_scene + B_image) / bandwidth

where t_tile is the median tile time measured on a worker (render only), t_scene the time a
worker takes to unpickle and prepare the scene (its first tile minus the median), B_scene
the pickled scene (sent to each node once, in parallel), B_image the pixels coming back to
the driver, at an assumed bandwidth (``--gbps``, default 10 Gbit/s), plus the per-task
overhead Ray added here (distributed wall time minus the tile work it scheduled).
"""

import argparse
import math
import os
import pathlib
import statistics
import subprocess
import time

import lambert
import lambert.distributed as dist

ROOT = pathlib.Path(__file__).resolve().parents[3]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--renderer", default="raytrace")
    p.add_argument("--tiles", default="4x4")
    p.add_argument("--width", type=int, default=1920)
    p.add_argument("--height", type=int, default=1080)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--gbps", type=float, default=10.0)
    a = p.parse_args()
    nx, ny = (int(v) for v in a.tiles.split("x"))
    import ray

    cores = os.cpu_count()
    ray.init(num_cpus=cores, include_dashboard=False, log_to_driver=False, _node_ip_address="127.0.0.1")
    scene = lambert.load(ROOT / "scenes" / "showcase.toml")
    kw = dict(width=a.width, height=a.height, renderer=a.renderer)
    lambert.render(scene, **kw)  # prepare once (the local render reuses it; workers prepare their own)
    dist.render(scene, tiles=(nx, ny), **kw)  # start the workers
    local, distributed, runs = [], [], []
    for _ in range(a.rounds):
        t = time.perf_counter()
        ref = lambert.render(scene, **kw)
        local.append(time.perf_counter() - t)
        t = time.perf_counter()
        r = dist.render(scene, tiles=(nx, ny), **kw)
        distributed.append(time.perf_counter() - t)
        runs.append(dict(dist.last_run))
        assert r.color.tobytes() == ref.color.tobytes(), "the distributed image differs"
    best = min(range(a.rounds), key=lambda i: distributed[i])
    run = runs[best]
    tiles = run["pieces"]
    t_tile = statistics.median(s for r in runs for s in r["piece_seconds"])
    work = sum(run["piece_seconds"]) / cores
    overhead = (distributed[best] - work) / tiles
    image_bytes = a.width * a.height * 12
    cpu = subprocess.run(["sh", "-c", "lscpu | sed -n 's/^Model name: *//p'"], capture_output=True,
                         text=True).stdout.strip()
    print(f"CPU: {cpu}, {cores} cores; showcase {a.width}×{a.height} {a.renderer}, {nx}×{ny} tiles")
    print(f"local (one process, {cores} threads): best {min(local):.3f} s, median {statistics.median(local):.3f} s")
    print(f"Ray ({cores} workers, 1 thread each): best {min(distributed):.3f} s, "
          f"median {statistics.median(distributed):.3f} s")
    print(f"distributed / local: {min(distributed) / min(local):.2f} (best), "
          f"{statistics.median(distributed) / statistics.median(local):.2f} (median)")
    print(f"tile: median {t_tile * 1e3:.1f} ms of render; Ray overhead per tile here "
          f"{overhead * 1e3:.1f} ms; scene pickle {run['scene_bytes'] / 1e6:.1f} MB, image {image_bytes / 1e6:.1f} MB")
    bw = a.gbps * 1e9 / 8
    print(f"projection (N nodes of {cores} cores like this one, {a.gbps:g} Gbit/s; t_scene from the first run):")
    first = runs[0]["piece_seconds"]
    t_scene = max(0.0, max(first) - t_tile)
    for n in [1, 2, 4, 8, 16]:
        waves = math.ceil(tiles / (n * cores))
        t = t_scene + waves * (t_tile + overhead) + (run["scene_bytes"] + image_bytes) / bw
        print(f"  N = {n:2d}: {t:.3f} s  (speed-up over local {min(local) / t:.2f}×)")
    ray.shutdown()


if __name__ == "__main__":
    main()
