"""``lambert-ray``: ``lambert render`` on a Ray cluster (the console script of the Python
package; the Rust CLI does not link Python).

    lambert-ray scenes/showcase.toml -o showcase.png --address auto --tiles 8x8
    lambert-ray model.glb --width 3840 --height 2160 --set spp=16 --aov depth

The flags are ``lambert render``'s (``--width``, ``--spp``, ``--renderer``, ``--aov``,
``--set key=value``, ...) plus ``--address`` (``auto`` for the cluster this machine belongs
to, ``ray://HOST:10001`` for a remote one, none for a Ray started here), ``--tiles`` and
``--cpus-per-task``. The image equals ``lambert render``'s bit for bit.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time
from typing import List, Optional

from . import _lambert


def _tiles(text: str):
    try:
        nx, ny = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NXxNY (e.g. 4x4), got '{text}'") from None
    return nx, ny


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="lambert-ray", description="Render a scene or model with Lambert on a Ray cluster, as tiles.")
    p.add_argument("scene", metavar="SCENE|MODEL", help="scene file (.toml) or model (.obj, .gltf, .glb, .ply)")
    p.add_argument("-o", "--output", metavar="FILE", help="output image (.png or .exr); default <scene stem>.png")
    p.add_argument("--address", help="Ray address: auto, ray://HOST:10001, HOST:PORT; default: a local Ray")
    p.add_argument("--tiles", type=_tiles, default=(4, 4), metavar="NXxNY", help="tiles across and down (4x4)")
    p.add_argument("--cpus-per-task", type=float, default=1, help="CPUs each tile reserves and renders with")
    for flag, key in [("--width", "width"), ("--height", "height"), ("--spp", "spp"), ("--seed", "seed"),
                      ("--camera", "camera")]:
        p.add_argument(flag, type=int, dest=key, help=f"setting `{key}`")
    for flag in ["renderer", "shading", "specular", "visibility"]:
        p.add_argument(f"--{flag}", dest=flag, help=f"setting `{flag}`")
    p.add_argument("--aov", action="append", dest="aovs", metavar="NAME", help="an extra output (repeatable)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="any render setting")
    p.add_argument("--allow-path", action="append", default=[], metavar="DIR",
                   help="a folder the scene may name files in besides its own")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    """The console script; returns the exit status (0, or 1 with the error on stderr)."""
    args = _parser().parse_args(argv)
    try:
        from . import distributed

        settings = {}
        for assignment in args.set:
            key, sep, value = assignment.partition("=")
            if not sep or not key.strip():
                raise ValueError(f"invalid --set: '{assignment}' is not key=value")
            settings[key.strip()] = _lambert.parse_setting(value)
        # Dedicated flags win over --set, as in `lambert render`.
        for key in ["width", "height", "spp", "seed", "camera", "renderer", "shading", "specular", "visibility",
                    "aovs"]:
            if getattr(args, key) is not None:
                settings[key] = getattr(args, key)
        scene = _lambert.load(args.scene, allow_paths=args.allow_path or None)
        output = pathlib.Path(args.output or pathlib.Path(args.scene).name.split(".")[0] + ".png")
        # As `lambert render`: a writable output that is none of the scene's files, before rendering.
        scene.check_output(output, scene.render_settings(**settings)["aovs"])
        start = time.perf_counter()
        result = distributed.render(scene, tiles=args.tiles, address=args.address,
                                    cpus_per_task=args.cpus_per_task, **settings)
        written = result.save(output)
        if not args.quiet:
            run = distributed.last_run
            print(f"{output}: {result.width}×{result.height}, {run['pieces']} tiles on {run['workers']} workers, "
                  f"rendered in {time.perf_counter() - start:.2f} s; wrote {', '.join(str(w) for w in written)}")
        return 0
    except (ValueError, OSError, ImportError, RuntimeError) as e:
        print(f"lambert-ray: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
