#!/usr/bin/env bash
# The path tracer against Mitsuba 3 (llvm_ad_rgb, all cores) on Mitsuba's own Cornell box,
# ALTERNATING in one run, ROUNDS times: 512 × 512, 64 spp, path depth 8 (Mitsuba's count;
# Lambert's max_depth 6) and the direct-lighting render (Mitsuba's `direct`, Lambert's
# max_depth 0). Prints each side's time per round and the median ratio; then the error of
# each side's 64-spp image against a Mitsuba reference of REF_SPP spp (relative MSE and RMSE,
# by ../shared/bench/peers/compare_images.py when its FLIP dependency is there).
#
#   ROUNDS=3 bash scripts/bench_path.sh          # BIN=target/release/lambert by default
#
# Needs the peers' venv (../shared/bench/peers/setup.sh); skips with a message without it.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PEERS_DIR=${PEERS_DIR:-$ROOT/../shared/bench/peers}
export PEERS_ROOT=${PEERS_ROOT:-$HOME/.cache/lambert-peers}
PY=$PEERS_ROOT/venv/bin/python
ROUNDS=${ROUNDS:-3}
REF_SPP=${REF_SPP:-1024}
BIN=${BIN:-$ROOT/target/release/lambert}
LOGS=$ROOT/target/bench
mkdir -p "$LOGS"
if [ ! -x "$PY" ] || ! "$PY" -c "import mitsuba" 2>/dev/null; then
    echo "bench_path: no Mitsuba in $PEERS_ROOT/venv (run $PEERS_DIR/setup.sh); skipped"
    exit 0
fi
[ -x "$BIN" ] || cargo build --release -p lambert-cli
lscpu | grep -E "Model name|^CPU\(s\)" || true
: >"$LOGS/path_times.txt"
for r in $(seq 1 "$ROUNDS"); do
    "$PY" "$PEERS_DIR/bench_mitsuba.py" --variants llvm_ad_rgb --cases cornell_path,cornell_direct --reps 1 \
        >"$LOGS/path_mitsuba_$r.log" 2>&1
    for case in path direct; do
        ms=$(grep "RESULT mitsuba llvm_ad_rgb cornell_$case " "$LOGS/path_mitsuba_$r.log" | sed 's/.*render_best_ms \([0-9.]*\).*/\1/')
        echo "$r mitsuba $case $ms" >>"$LOGS/path_times.txt"
    done
    for case in path direct; do
        depth=6; [ "$case" = direct ] && depth=0
        out="$LOGS/lambert_cornell_$case.exr"
        ms=$("$BIN" render scenes/cornell_mitsuba.toml --spp 64 --set max_depth=$depth \
            --set filter=gaussian --set filter_radius=2 -o "$out" --stats 2>&1 \
            | grep "trace and shade ms" | sed 's/.*: *//')
        echo "$r lambert $case $ms" >>"$LOGS/path_times.txt"
    done
done
"$PY" - "$LOGS/path_times.txt" <<'PYEOF'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
for case in ("path", "direct"):
    m = [float(r[3]) for r in rows if r[1] == "mitsuba" and r[2] == case]
    l = [float(r[3]) for r in rows if r[1] == "lambert" and r[2] == case]
    ratios = [a / b for a, b in zip(l, m)]
    print(f"cornell {case}: Lambert {statistics.median(l):.0f} ms, Mitsuba {statistics.median(m):.0f} ms, "
          f"Lambert/Mitsuba median {statistics.median(ratios):.2f} (range {min(ratios):.2f}-{max(ratios):.2f})")
PYEOF

# The error against a converged Mitsuba render, and the equal-time error ratio.
REF=$PEERS_ROOT/out/mitsuba_ref_cornell_path_${REF_SPP}spp.npy
if [ ! -f "$REF" ]; then
    "$PY" "$PEERS_DIR/bench_mitsuba.py" --variants llvm_ad_rgb --cases none --reference "$REF_SPP" \
        >"$LOGS/path_mitsuba_ref.log" 2>&1
fi
"$PY" "$PEERS_DIR/compare_images.py" "$REF" "$LOGS/lambert_cornell_path.exr" 2>&1 | grep QUALITY || true
"$PY" "$PEERS_DIR/compare_images.py" "$REF" "$PEERS_ROOT/out/mitsuba_llvm_ad_rgb_cornell_path.npy" 2>&1 | grep QUALITY || true
"$PY" - "$LOGS/path_times.txt" "$REF" "$LOGS/lambert_cornell_path.exr" "$PEERS_ROOT/out/mitsuba_llvm_ad_rgb_cornell_path.npy" <<'PYEOF'
import statistics, sys
import numpy as np
import mitsuba as mi
mi.set_variant("scalar_rgb")
times, ref, lam, mit = sys.argv[1:]
load = lambda p: (np.load(p) if p.endswith(".npy") else np.array(mi.Bitmap(p)))[..., :3].astype(np.float64)
r = load(ref)
rel = lambda a: float((((a - r) ** 2) / (r ** 2 + 0.01)).mean())
el, em = rel(load(lam)), rel(load(mit))
rows = [l.split() for l in open(times) if l.strip()]
tl = statistics.median(float(x[3]) for x in rows if x[1] == "lambert" and x[2] == "path")
tm = statistics.median(float(x[3]) for x in rows if x[1] == "mitsuba" and x[2] == "path")
print(f"cornell path 64 spp vs Mitsuba {ref.rsplit('_', 1)[-1][:-4]} reference: relative MSE Lambert {el:.3e}, "
      f"Mitsuba {em:.3e}; equal-time error ratio (Lambert/Mitsuba) {el * tl / (em * tm):.2f}")
PYEOF
