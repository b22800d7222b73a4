"""Rendering on a Ray cluster, when one machine is not enough.

:func:`render` splits one image into tiles, :func:`render_frames` an animation into frames;
Ray schedules them. The scene is put in Ray's object store once per call, so it reaches
each node once, and each worker process unpickles it on its first task of the call and
keeps it (with the acceleration structures its first render builds) for the rest.
Workers render with the same engine as :func:`lambert.render`; the driver pastes the tiles
together in the engine (``Film.paste``).

The image equals a single-machine render bit for bit: a tile is the ``crop`` setting,
which renders the whole image's tiles and samples, seeded per pixel, so where a piece is
rendered does not matter. A task whose worker dies (a killed process, a lost node) is run
again by Ray (``max_retries``), and the output is still complete. Exceptions from the
engine (a bad setting, a missing camera) are not retried: they are raised on the driver
with the engine's message, and settings are checked on the driver before anything is sent.

Ray is optional (``pip install "ray>=2.9"``). With no Ray running, the first call starts a
local one (``ray.init()``); to use a cluster, call ``ray.init(address=...)`` first or pass
``address="auto"`` / ``"ray://HOST:10001"``. Every node needs the same ``lambert`` wheel.

>>> import lambert, lambert.distributed               # doctest: +SKIP
>>> scene = lambert.load("scenes/showcase.toml")       # doctest: +SKIP
>>> result = lambert.distributed.render(scene, tiles=(4, 4), address="auto")  # doctest: +SKIP
>>> result.save("showcase.png")                        # doctest: +SKIP
"""

from __future__ import annotations

import os
import pickle
import time
from collections import OrderedDict
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

from . import _lambert

__all__ = ["render", "render_frames", "last_run"]

#: What the last :func:`render` or :func:`render_frames` call did, for measurements:
#: ``pieces``, ``seconds`` (wall time on the driver), ``scene_bytes`` (the pickled scene
#: put in the object store), ``workers`` (distinct worker processes),
#: ``scene_loads`` (how many times a worker unpickled the scene) and ``piece_seconds``
#: (each piece's render time on its worker).
last_run: Dict[str, Any] = {}

# The scenes a worker process has unpickled, by the key of their call (a few, oldest out).
_SCENES: "OrderedDict[str, _lambert.Scene]" = OrderedDict()
_SCENES_KEPT = 4

_task = None


def _ray():
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('lambert.distributed needs Ray: pip install "ray>=2.9"') from e
    return ray


def _connect(ray, address: Optional[str]) -> None:
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)


def _scene(ray, key: str, refs: list) -> Tuple[_lambert.Scene, bool]:
    """The scene of the call ``key``, unpickled from the object store on first use."""
    scene = _SCENES.get(key)
    if scene is not None:
        _SCENES.move_to_end(key)
        return scene, False
    scene = pickle.loads(ray.get(refs[0]))
    _SCENES[key] = scene
    while len(_SCENES) > _SCENES_KEPT:
        _SCENES.popitem(last=False)
    return scene, True


def _inject(fault: Optional[dict], piece: int) -> None:
    """Testing: the first attempt of piece ``fault["piece"]`` dies as a killed worker does
    (``mode="exit"``) or raises (``mode="raise"``); a marker file makes it happen once."""
    if not fault or fault.get("piece") != piece:
        return
    marker = fault["marker"]
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return
    os.close(fd)
    if fault.get("mode", "exit") == "exit":
        os._exit(1)
    raise RuntimeError(f"injected failure of piece {piece}")


def _render_piece(key: str, refs: list, piece: int, camera: Any, settings: dict, fault: Optional[dict]):
    """One task: a piece (a tile or a frame) rendered on a worker."""
    ray = _ray()
    scene, loaded = _scene(ray, key, refs)
    _inject(fault, piece)
    start = time.perf_counter()
    result = _lambert.render(scene, camera, **settings)
    info = {"pid": os.getpid(), "node": ray.get_runtime_context().get_node_id(), "loaded": loaded,
            "seconds": time.perf_counter() - start}
    return result, info


def _remote(ray):
    global _task
    if _task is None:
        _task = ray.remote(_render_piece)
    return _task


def _spans(size: int, n: int) -> List[Tuple[int, int]]:
    """``size`` pixels cut into ``n`` spans, on the rasterizer's 64-pixel tile boundaries when
    each span can have at least one tile (so no tile is rendered by two pieces)."""
    unit = 64 if size >= 64 * n else 1
    cuts = sorted({min(size, round(i * size / n / unit) * unit) for i in range(n + 1)} | {0, size})
    return [(a, b - a) for a, b in zip(cuts, cuts[1:]) if b > a]


def _run(pieces: list, address: Optional[str], scene: _lambert.Scene, max_retries: int,
         cpus_per_task: float, progress: Optional[Callable[[int, int], Any]], fault: Optional[dict]) -> list:
    """Runs ``pieces`` (``(camera, settings)`` pairs) as Ray tasks; their results in order."""
    ray = _ray()
    _connect(ray, address)
    start = time.perf_counter()
    data = pickle.dumps(scene, protocol=pickle.HIGHEST_PROTOCOL)
    ref = ray.put(data)
    key = ref.hex()
    task = _remote(ray).options(num_cpus=cpus_per_task, max_retries=max_retries, retry_exceptions=False)
    futures = [task.remote(key, [ref], i, cam, s, fault) for i, (cam, s) in enumerate(pieces)]
    index = {f: i for i, f in enumerate(futures)}
    out: List[Any] = [None] * len(futures)
    pending = list(futures)
    try:
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for f in ready:
                out[index[f]] = ray.get(f)
            if progress is not None:
                progress(len(futures) - len(pending), len(futures))
    except BaseException:
        for f in pending:
            ray.cancel(f, force=True)
        raise
    last_run.clear()
    last_run.update(
        pieces=len(pieces),
        seconds=time.perf_counter() - start,
        scene_bytes=len(data),
        workers=len({(i["node"], i["pid"]) for _, i in out}),
        scene_loads=sum(1 for _, i in out if i["loaded"]),
        piece_seconds=[i["seconds"] for _, i in out],
    )
    return [r for r, _ in out]


def _settings(scene: _lambert.Scene, cpus_per_task: float, settings: dict) -> dict:
    """The settings every piece renders with (checked here, on the driver), and each task's
    threads: its share of the node (``cpus_per_task``) unless ``threads`` is given."""
    given = {k: v for k, v in settings.items() if v is not None}
    if "threads" not in given:
        given["threads"] = max(1, int(cpus_per_task))
    scene.render_settings(**given)
    return given


def render(
    scene: _lambert.Scene,
    camera: Union[None, int, str, _lambert.Camera] = None,
    *,
    tiles: Tuple[int, int] = (4, 4),
    address: Optional[str] = None,
    max_retries: int = 3,
    cpus_per_task: float = 1,
    progress: Optional[Callable[[int, int], Any]] = None,
    _fault: Optional[dict] = None,
    **settings: Any,
) -> _lambert.Result:
    """Renders ``scene`` on Ray as ``tiles = (nx, ny)`` pieces and returns the assembled
    :class:`lambert.Result`, equal bit for bit to ``lambert.render(scene, camera, **settings)``.

    ``settings`` are :func:`lambert.render`'s (``width``, ``renderer``, ``spp``, ``aovs``,
    any key of ``lambert.settings()``). Each task reserves ``cpus_per_task`` CPUs of its
    node and renders with as many threads. ``progress(done, total)`` is called on the
    driver as pieces arrive. Statistics of the result are summed over the pieces.
    """
    nx, ny = tiles
    if not (isinstance(nx, int) and isinstance(ny, int) and nx >= 1 and ny >= 1):
        raise ValueError(f"invalid tiles: expected two integers ≥ 1, got {tiles!r}")
    given = _settings(scene, cpus_per_task, settings)
    resolved = scene.render_settings(**given)
    if resolved["crop"]:
        raise ValueError("invalid crop: lambert.distributed.render renders the whole image (it sets crop per tile)")
    width, height = resolved["width"], resolved["height"]
    if nx > width or ny > height:
        raise ValueError(f"invalid tiles: {nx}×{ny} tiles for a {width}×{height} image")
    windows = [(x, y, w, h) for (y, h) in _spans(height, ny) for (x, w) in _spans(width, nx)]
    pieces = [(camera, dict(given, crop=[x, y, w, h])) for (x, y, w, h) in windows]
    results = _run(pieces, address, scene, max_retries, cpus_per_task, progress, _fault)
    return _lambert.Result._assemble(width, height, [(x, y, r) for (x, y, _, _), r in zip(windows, results)])


def render_frames(
    scene: _lambert.Scene,
    cameras: Sequence[Union[int, str, _lambert.Camera]],
    *,
    address: Optional[str] = None,
    max_retries: int = 3,
    cpus_per_task: float = 1,
    progress: Optional[Callable[[int, int], Any]] = None,
    _fault: Optional[dict] = None,
    **settings: Any,
) -> List[_lambert.Result]:
    """Renders ``scene`` through each of ``cameras`` (an animation, a dataset's views), one
    Ray task per frame, and returns the results in order; each equals
    ``lambert.render(scene, camera, **settings)`` bit for bit. Arguments as :func:`render`.
    """
    cameras = list(cameras)
    if not cameras:
        return []
    given = _settings(scene, cpus_per_task, settings)
    return _run([(c, given) for c in cameras], address, scene, max_retries, cpus_per_task, progress, _fault)
