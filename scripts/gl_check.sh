#!/usr/bin/env bash
# The independent OpenGL cross-check (tests/gl/compare_gl.py): renders one scene with Mesa
# llvmpipe (EGL, via moderngl) and with target/release/lambert, and compares depth, coverage,
# object ids and colour. Installs what it needs:
#   - Mesa's EGL/GL packages (apt-get, only if libEGL_mesa or libGL.so.1 is missing; needs root),
#   - a Python venv at ${LAMBERT_VENV:-$HOME/.cache/lambert-test-venv} with tests/gl/requirements.txt.
# Usage: bash scripts/gl_check.sh [--self-test] [compare_gl.py options]
# Build first: cargo build --release -p lambert-cli  (or set LAMBERT_BIN).
set -euo pipefail
cd "$(dirname "$0")/.."

VENV=${LAMBERT_VENV:-$HOME/.cache/lambert-test-venv}
BIN=${LAMBERT_BIN:-target/release/lambert}

# glcontext (moderngl's EGL backend) opens libEGL.so.1 and libGL.so.1 (ctypes find_library),
# so libgl1 is installed too: Debian's EGL packages do not pull it in.
LIBS=$(ldconfig -p 2>/dev/null || true)  # captured first: grep -q on a pipe + pipefail = SIGPIPE
if [[ "$LIBS" != *libEGL_mesa.so* || "$LIBS" != *libGL.so.1* ]]; then
  echo "gl_check: installing Mesa EGL (libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libgl1)"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libgl1 >/dev/null
fi

if [ ! -x "$VENV/bin/python" ]; then
  echo "gl_check: creating venv $VENV"
  python3 -m venv "$VENV"
fi
# pip is quick when everything is already installed.
"$VENV/bin/pip" install -q --disable-pip-version-check -r tests/gl/requirements.txt

if [[ " $* " != *" --self-test "* ]] && [ ! -x "$BIN" ]; then
  echo "gl_check: $BIN not found; build it with: cargo build --release -p lambert-cli" >&2
  exit 2
fi
exec "$VENV/bin/python" tests/gl/compare_gl.py --lambert "$BIN" "$@"
