#!/usr/bin/env bash
# THE test command: formatting, lints, every test, and the OpenGL cross-check.
#   bash scripts/test.sh
# Needs Rust (cargo fmt, clippy) and Python 3 with venv; scripts/test_python.sh installs the Python
# package's build and test tools from PyPI, scripts/gl_check.sh installs Mesa's EGL packages (as root)
# and its Python packages itself.
set -euo pipefail
cd "$(dirname "$0")/.."
START=$SECONDS
step() { printf '\n==> %s  [%ds]\n' "$*" "$((SECONDS - START))"; }
trap 'rc=$?; if [ $rc -ne 0 ]; then printf "\ntest.sh: FAILED (exit %d) after %ds\n" "$rc" "$((SECONDS - START))"; fi' EXIT

step "cargo fmt --all --check"
cargo fmt --all --check

step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo doc -p lambert -p lambert-bench --no-deps (warnings denied: every intra-doc link resolves)"
RUSTDOCFLAGS="-D warnings" cargo doc -p lambert -p lambert-bench --no-deps

step "cargo test --workspace"
cargo test --workspace

step "bash scripts/test_python.sh (the Python package: wheel, pytest, doctests)"
bash scripts/test_python.sh

# `cargo test` built the CLI with the test profile (opt-level 2): the cross-check uses that
# binary, so CI compiles the workspace twice (clippy, tests) and not a third time.
step "bash scripts/gl_check.sh (target/debug/lambert)"
LAMBERT_BIN=target/debug/lambert bash scripts/gl_check.sh

printf '\ntest.sh: ALL PASSED in %ds (fmt, clippy, tests, Python package, OpenGL cross-check)\n' "$((SECONDS - START))"
