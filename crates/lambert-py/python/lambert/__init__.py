"""Lambert: a CPU rendering engine (z-buffer rasterizer and Whitted ray tracer over one
scene model), from Python.

>>> import lambert
>>> scene = lambert.Scene.from_dict({
...     "camera": [{"eye": [0, 0, 4], "look_at": [0, 0, 0]}],
...     "light": [{"type": "point", "position": [2, 3, 4]}],
...     "object": [{"shape": "sphere", "radius": 1}],
... })
>>> result = lambert.render(scene, width=64, height=48, renderer="raytrace", aovs=["distance"])
>>> result.color.shape
(48, 64, 3)
>>> round(float(result.distance[24, 32]), 2)   # the eye is 4 from the centre, 3 from the sphere
3.0

Everything renders in the Rust engine, with the GIL released; this package re-exports the
extension module ``lambert._lambert`` and adds thin Python glue over it (``turntable``, and ``lambert.distributed`` for Ray).
"""

from ._lambert import NO_ID, Camera, Result, Scene, __version__, load, parse_setting, render, settings
from .turntable import turntable

__all__ = ["NO_ID", "Camera", "Result", "Scene", "__version__", "load", "parse_setting", "render", "settings",
           "turntable"]
