#!/usr/bin/env bash
# The Python package's tests: a venv of its own (target/py-venv) with maturin, numpy, trimesh,
# Ray (the distributed tests start a local Ray of two CPUs), imageio (turntables) and pytest
# from PyPI, the wheel built by maturin (profile `python`: optimized, no debug info)
# and installed into it, then pytest over crates/lambert-py/tests (which also runs every
# docstring example as a doctest).
#   bash scripts/test_python.sh [pytest args]
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=target/py-venv
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --disable-pip-version-check "maturin>=1.5,<2" "numpy>=1.21" pytest trimesh "ray>=2.9" imageio pillow imageio-ffmpeg
rm -rf target/py-wheels
"$VENV/bin/maturin" build --quiet --profile python -m crates/lambert-py/Cargo.toml -o target/py-wheels
"$VENV/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps target/py-wheels/lambert-*.whl
# From the repository root, so `import lambert` is the installed wheel (not the source tree).
"$VENV/bin/python" -m pytest -q -p no:cacheprovider crates/lambert-py/tests "$@"
