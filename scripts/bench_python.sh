#!/usr/bin/env bash
# The Python package's per-frame overhead over the Rust render loop, measured in one run on
# THIS machine: the same file, the same size, the same number of frames, each side run
# ROUNDS times in turn (best of the medians is reported).
#
#   bash scripts/bench_python.sh [MODEL]     # default: the peers' 20k-triangle sphere
#   FRAMES=100 ROUNDS=3 bash scripts/bench_python.sh
#
# Builds the example `render_loop` and a release wheel into its own venv (target/py-bench-venv).
set -euo pipefail
cd "$(dirname "$0")/.."
PEERS_ROOT=${PEERS_ROOT:-$HOME/.cache/lambert-peers}
MODEL=${1:-$PEERS_ROOT/inputs/sphere_20k.obj}
FRAMES=${FRAMES:-100}
ROUNDS=${ROUNDS:-3}
if [ ! -f "$MODEL" ]; then
  echo "bench_python: $MODEL is absent (run ../shared/bench/peers/setup.sh, or name a model)"
  exit 1
fi
VENV=target/py-bench-venv
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --disable-pip-version-check "maturin>=1.5,<2" "numpy>=1.21"
rm -rf target/py-bench-wheels
"$VENV/bin/maturin" build --quiet --release -m crates/lambert-py/Cargo.toml -o target/py-bench-wheels
"$VENV/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps target/py-bench-wheels/lambert-*.whl
cargo build --release -q -p lambert --example render_loop
: >target/bench-python.txt
for _ in $(seq "$ROUNDS"); do
  target/release/examples/render_loop "$MODEL" --frames "$FRAMES" | tee -a target/bench-python.txt
  "$VENV/bin/python" crates/lambert-py/bench/loop_overhead.py "$MODEL" --frames "$FRAMES" | tee -a target/bench-python.txt
done
python3 - target/bench-python.txt <<'PY'
import statistics, sys
rows = {"rust": [], "python": []}
for line in open(sys.argv[1]):
    w = line.split()
    if w[:1] == ["RESULT"]:
        kv = {w[i]: w[i + 1] for i in range(len(w) - 1)}
        rows[w[1]].append(float(kv["median_ms"]))
# Each round's two loops ran back to back: compare them pairwise (the host's load drifts).
over = [100 * (p / r - 1) for r, p in zip(rows["rust"], rows["python"])]
print("median frame per round (Rust, Python ms):",
      ", ".join(f"({r:.3f}, {p:.3f})" for r, p in zip(rows["rust"], rows["python"])))
print(f"Python overhead per round: {', '.join(f'{o:+.1f} %' for o in over)}; "
      f"median {statistics.median(over):+.1f} %")
PY
