"""Ctrl-C stops a long render within a second."""

import _thread
import threading
import time

import pytest

import lambert


def long_scene():
    return lambert.Scene.from_dict({
        "camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
        "material": [{"name": "mirror", "reflectivity": 0.8}],
        "light": [{"type": "point", "position": [2, 3, 4]}],
        "object": [{"shape": "sphere", "radius": 1, "material": "mirror"},
                   {"shape": "plane", "translate": [0, -1, 0]}],
    })


def test_keyboard_interrupt_stops_a_render_within_a_second():
    s = long_scene()
    lambert.render(s, width=8, height=8, renderer="raytrace")  # prepared before timing
    # Uninterrupted, this render would take minutes: 1600 × 1200 pixels × 64 samples.
    sent = []

    def interrupt():
        time.sleep(0.5)
        sent.append(time.monotonic())
        _thread.interrupt_main()

    threading.Thread(target=interrupt, daemon=True).start()
    start = time.monotonic()
    seen = []
    with pytest.raises(KeyboardInterrupt):
        lambert.render(s, width=1600, height=1200, renderer="raytrace", spp=64,
                       progress=lambda done, total: seen.append((done, total)))
    stopped = time.monotonic()
    # It was stopped, not finished: most rows were never rendered.
    assert not seen or max(seen)[0] < max(seen)[1] / 2, max(seen)
    assert sent, "the render ended before the interrupt"
    assert stopped - sent[0] < 1.0, f"stopped {stopped - sent[0]:.2f} s after Ctrl-C"
    assert stopped - start < 3.0
    # The scene renders again afterwards.
    assert lambert.render(s, width=8, height=8, renderer="raytrace").color.shape == (8, 8, 3)


def test_keyboard_interrupt_stops_a_raster_render():
    s = long_scene()
    sent = []

    def interrupt():
        time.sleep(0.5)
        sent.append(time.monotonic())
        _thread.interrupt_main()

    threading.Thread(target=interrupt, daemon=True).start()
    seen = []
    with pytest.raises(KeyboardInterrupt):
        lambert.render(s, width=2048, height=2048, spp=64, progress=lambda done, total: seen.append((done, total)))
    assert sent and time.monotonic() - sent[0] < 1.0
    assert not seen or max(seen)[0] < max(seen)[1] / 2, max(seen)
