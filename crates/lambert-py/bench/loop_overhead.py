"""The Python package's per-frame overhead: the render loop of
`crates/lambert/examples/render_loop.rs` through `lambert.render` (settings, the GIL
released, the film to numpy arrays), on the same file at the same size.

    python crates/lambert-py/bench/loop_overhead.py MODEL [--frames 100] [--width 640] [--height 480]

`scripts/bench_python.sh` builds both and runs them in turn.
"""

import argparse
import os
import time

import lambert


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("model")
    p.add_argument("--frames", type=int, default=100)
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=480)
    a = p.parse_args()
    scene = lambert.load(a.model)
    r = lambert.render(scene, width=a.width, height=a.height)  # prepares what the renders reuse
    times = []
    for _ in range(a.frames):
        t = time.perf_counter()
        r = lambert.render(scene, width=a.width, height=a.height)
        times.append((time.perf_counter() - t) * 1e3)
    assert r.color.shape == (a.height, a.width, 3)
    times.sort()
    print(f"RESULT python render_loop {os.path.basename(a.model)} {a.width}x{a.height} frames {a.frames} "
          f"median_ms {times[len(times) // 2]:.3f} best_ms {times[0]:.3f}")


if __name__ == "__main__":
    main()
