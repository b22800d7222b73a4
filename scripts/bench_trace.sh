#!/usr/bin/env bash
# Ray-casting benchmark beside Embree 4 (embreex) and Mitsuba 3 (Embree 3 inside), measured in
# ONE run on THIS machine (absolute times drift between machines; compare the ratios).
#
#   bash scripts/bench_trace.sh            # REPS=3 by default
#   REPS=5 bash scripts/bench_trace.sh
#
# 1. bash ../shared/bench/peers/setup.sh   (peers venv + deterministic inputs in $PEERS_ROOT)
# 2. cargo build --release -p lambert-cli
# 3. bench_embree.py (closest hit, any hit, BVH commit, 2 processes; writes the primid refs)
# 4. bench_mitsuba.py --variants llvm_ad_rgb --cases rays_1m,rays_20k (ray_intersect_preliminary)
# 5. scripts/embree_memory.py: Embree's BVH memory (resident-memory growth at commit)
# 6. lambert bench-trace for sphere_1m, sphere_20k and the Stanford dragon
# 7. a summary: Lambert Mrays/s / peer Mrays/s (above 1: Lambert faster), build ms ratio
#    (below 1: Lambert faster), bytes per triangle
# Logs go to target/bench/trace_*. Without ../shared the peers are skipped (Lambert only).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PEERS_DIR=${PEERS_DIR:-$ROOT/../shared/bench/peers}
ASSETS=${ASSETS:-$ROOT/../shared/assets}
export PEERS_ROOT=${PEERS_ROOT:-$HOME/.cache/lambert-peers}
REPS=${REPS:-3}
LOGS=$ROOT/target/bench
BIN=$ROOT/target/release/lambert
RESULTS=$LOGS/trace_results.txt
mkdir -p "$LOGS"
: >"$RESULTS"
: >"$LOGS/trace_lambert.log"
: >"$LOGS/trace_embree_memory.log"

HAVE_PEERS=1
if [ ! -d "$PEERS_DIR" ]; then
  echo "bench_trace: $PEERS_DIR is absent: skipping Embree and Mitsuba (Lambert figures only)"
  HAVE_PEERS=0
fi
if [ "$HAVE_PEERS" = 1 ]; then
  echo "==> peers setup ($PEERS_ROOT)"
  bash "$PEERS_DIR/setup.sh"
fi

echo "==> cargo build --release -p lambert-cli"
cargo build --release -p lambert-cli

if [ "$HAVE_PEERS" = 1 ]; then
  PY=$PEERS_ROOT/venv/bin/python
  echo "==> Embree 4 (bench_embree.py --reps $REPS)"
  "$PY" "$PEERS_DIR/bench_embree.py" --reps "$REPS" --no-trimesh | tee "$LOGS/trace_embree.log"
  grep '^RESULT' "$LOGS/trace_embree.log" >>"$RESULTS" || true
  echo "==> Mitsuba 3 (bench_mitsuba.py rays_1m, rays_20k)"
  "$PY" "$PEERS_DIR/bench_mitsuba.py" --variants llvm_ad_rgb --cases rays_1m,rays_20k --reps "$REPS" \
    | tee "$LOGS/trace_mitsuba.log" || echo "bench_trace: bench_mitsuba.py failed (see the log)"
  grep '^RESULT' "$LOGS/trace_mitsuba.log" >>"$RESULTS" || true
  echo "==> Embree memory (scripts/embree_memory.py)"
  for mesh in sphere_1m sphere_20k; do
    "$PY" scripts/embree_memory.py "$PEERS_DIR" "$mesh" | tee -a "$LOGS/trace_embree_memory.log" \
      || echo "bench_trace: embree_memory.py failed"
  done
  grep '^RESULT' "$LOGS/trace_embree_memory.log" >>"$RESULTS" || true
fi

echo "==> lambert bench-trace (--reps $REPS)"
for mesh in sphere_1m sphere_20k; do
  "$BIN" bench-trace --mesh "$mesh" --reps "$REPS" | tee -a "$LOGS/trace_lambert.log"
done
DRAGON=$ASSETS/meshes/stanford-dragon/dragon_vrip.ply.gz
if [ -f "$DRAGON" ]; then
  "$BIN" bench-trace --mesh "$DRAGON" --reps "$REPS" | tee -a "$LOGS/trace_lambert.log"
else
  echo "bench_trace: $DRAGON is absent: no dragon figures"
fi
grep '^RESULT' "$LOGS/trace_lambert.log" >>"$RESULTS" || true

echo
echo "==> summary ($RESULTS)"
python3 - "$RESULTS" <<'PY'
import sys
R = {}
for line in open(sys.argv[1]):
    w = line.split()
    if len(w) < 4 or w[0] != "RESULT":
        continue
    kv = {w[i]: w[i + 1] for i in range(len(w) - 1)}
    who = w[1]
    if who == "lambert" and w[2] == "trace":
        R[("lambert", w[3], w[4])] = kv
    elif who == "embree":
        R[("embree", w[2], w[3])] = kv
    elif who == "mitsuba":
        R[("mitsuba", w[3], w[4] if len(w) > 4 else "")] = kv

def f(key, field):
    kv = R.get(key)
    try:
        return float(kv[field]) if kv else None
    except (KeyError, ValueError):
        return None

def ratio(a, b):
    return f"{a / b:.2f}" if a is not None and b else "-"

rows = []
for mesh, mits in (("sphere_1m", "rays_1m"), ("sphere_20k", "rays_20k")):
    # The faster of ray-by-ray and frustum packets of 4x4-pixel tiles (both printed by bench-trace).
    def best(what):
        v = [f(("lambert", mesh, w), "Mrays_per_s_best") for w in (what, what.replace("_1t", "_packet_1t").replace("_mt", "_packet_mt"))]
        v = [x for x in v if x is not None]
        return max(v) if v else None
    l1, lm = best("closest_hit_1t"), best("closest_hit_mt")
    o1, om = best("occluded_1t"), best("occluded_mt")
    e1 = f(("embree", mesh, "closest_hit_primid"), "Mrays_per_s_best")
    e2 = f(("embree", mesh, "closest_hit_primid_2proc"), "Mrays_per_s_best")
    eo = f(("embree", mesh, "occluded_any_hit"), "Mrays_per_s_best")
    mi = f(("mitsuba", mits, "scene_load_ms"), "Mrays_per_s_best")
    lb = f(("lambert", mesh, "build_ms"), "build_ms")
    eb = f(("embree", mesh, "bvh_commit_ms"), "bvh_commit_ms")
    bpt = f(("lambert", mesh, "build_ms"), "bytes_per_tri")
    ebpt = f(("embree", mesh, "commit_rss_bytes"), "bytes_per_tri")
    agree = f(("lambert", mesh, "primid_agreement"), "primid_agreement")
    hits = R.get(("lambert", mesh, "closest_hit_mt"), {}).get("hits", "-")
    ehits = R.get(("embree", mesh, "closest_hit_primid"), {}).get("hits", "-")
    print(f"\n{mesh}: hits lambert {hits} embree {ehits}; primid agreement {agree}")
    print(f"  bytes/triangle   : lambert {bpt}, embree {ebpt} (resident growth at commit) -> ratio {ratio(bpt, ebpt)}  (goal <= 1.0)")
    print(f"  primary 1 thread : lambert {l1} Mrays/s, embree {e1}  -> ratio {ratio(l1, e1)}")
    print(f"  primary all cores: lambert {lm} Mrays/s, embree 2proc {e2} -> {ratio(lm, e2)}, "
          f"mitsuba {mi} -> {ratio(lm, mi)}  (goal >= 1.0 vs mitsuba)")
    print(f"  any-hit 1 thread : lambert {o1} Mrays/s, embree {eo} -> {ratio(o1, eo)}  (goal >= 1.0); "
          f"all cores lambert {om}")
    print(f"  BVH build        : lambert {lb} ms, embree commit {eb} ms -> ratio {ratio(lb, eb)}  (goal <= 1.0)")
for key, kv in R.items():
    if key[0] == "lambert" and key[1] not in ("sphere_1m", "sphere_20k") and key[2] in ("build_ms", "closest_hit_mt", "closest_hit_1t", "occluded_1t"):
        print(f"{key[1]} {key[2]}: " + " ".join(f"{k} {v}" for k, v in kv.items() if k in ("build_ms", "tris", "bytes_per_tri", "Mrays_per_s_best", "hits")))
print("\nratios of Mrays/s: above 1 = Lambert faster; build ratio: below 1 = Lambert faster (same machine, same run)")
PY
