"""The prepared scene: built once, reused by every render, rebuilt after a change; no
memory growth over many renders."""

import math
import resource
import threading
import time

import numpy as np

import lambert
from conftest import quad, two_quads

ACCEL_BUILT = "acceleration structures built"
RASTER_BUILT = "raster meshes prepared"


def test_the_second_render_builds_nothing():
    s = two_quads()
    assert not s.is_prepared
    first = lambert.render(s, width=16, height=12, renderer="raytrace")
    assert s.is_prepared
    second = lambert.render(s, width=16, height=12, renderer="raytrace", spp=2)
    assert first.stats[ACCEL_BUILT] > 0 and second.stats[ACCEL_BUILT] == 0
    # The rasterizer tessellates analytic shapes once (meshes with normals need nothing).
    sphere = lambert.Scene.from_dict({"camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
                                      "object": [{"shape": "sphere", "radius": 1}]})
    r1 = lambert.render(sphere, width=16, height=12)
    r2 = lambert.render(sphere, width=16, height=12, spp=2)
    assert r1.stats[RASTER_BUILT] == 1 and r2.stats[RASTER_BUILT] == 0


def test_a_change_re_prepares_transparently():
    s = two_quads(cover=False)
    before = lambert.render(s, width=16, height=12, renderer="raytrace", aovs=["object_id"])
    v, f = quad(-3, 3, -3, 3)
    s.add_mesh(v - [0, 0, 1], f, name="backdrop")
    assert not s.is_prepared
    after = lambert.render(s, width=16, height=12, renderer="raytrace", aovs=["object_id"])
    assert after.stats[ACCEL_BUILT] > 0
    assert (before.object_id[0, 0], after.object_id[0, 0]) == (lambert.NO_ID, 2)


def _rss_kib():
    """The resident set now (Linux), else the peak."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * resource.getpagesize() // 1024
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def test_1000_views_of_one_prepared_scene_do_not_grow_memory():
    s = two_quads(cover=False)

    def views(n, renderer):
        for i in range(n):
            a = 2 * math.pi * i / n
            cam = lambert.Camera(eye=[2 * math.sin(a), 0.5, 2 * math.cos(a)], look_at=[0, 0, 0])
            r = lambert.render(s, cam, width=64, height=48, renderer=renderer, aovs=["depth", "object_id"])
            assert r.stats.get(ACCEL_BUILT, 0) == 0 and r.stats.get(RASTER_BUILT, 0) == 0
            r.color, r.depth, r.object_id

    lambert.render(s, width=64, height=48, renderer="raytrace")
    lambert.render(s, width=64, height=48)
    views(20, "raster")
    views(20, "raytrace")  # warm up: thread pools, allocator arenas
    before = _rss_kib()
    views(500, "raster")
    views(500, "raytrace")
    growth = _rss_kib() - before
    # One 64×48 film with two AOVs is ~60 KiB: a leak of a film per view would be 60 MiB.
    assert growth < 4 * 1024, f"RSS grew by {growth} KiB over 1000 renders"


def test_threads_render_one_scene_at_once_with_the_gil_released():
    s = two_quads(cover=False)
    cams = [lambert.Camera(eye=[x, 0.2, 2], look_at=[0, 0, 0]) for x in (-0.6, -0.2, 0.2, 0.6)]
    results, errors = [None] * 4, []

    def work(i):
        try:
            results[i] = lambert.render(s, cams[i], width=96, height=72, renderer="raytrace", spp=16).color
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    ticks, start = 0, time.monotonic()
    for t in threads:
        t.start()
    while any(t.is_alive() for t in threads):
        ticks += 1  # Python keeps running while the renders do
        time.sleep(0.001)
    assert not errors, errors
    elapsed = time.monotonic() - start
    for i in range(4):
        alone = lambert.render(s, cams[i], width=96, height=72, renderer="raytrace", spp=16).color
        assert np.array_equal(results[i], alone)
    assert elapsed < 0.05 or ticks > 5
