#!/usr/bin/env bash
# Incoherent rays (the peers' `common.incoherent_rays()`: 2,073,600 rays from inside the mesh in
# random directions) through Lambert, Embree 4 (1 thread) and Mitsuba 3 (all cores), ALTERNATING
# in one run, ROUNDS times, then the median and spread of each ratio.
#
#   ROUNDS=3 bash scripts/bench_incoherent.sh            # BIN=target/release/lambert by default
#
# Each round: Embree (closest + any hit, both meshes, best of REPS), Lambert bench-trace
# --cases incoherent on both meshes, Mitsuba llvm_ad_rgb incoherent_1m,incoherent_20k.
# Lambert also traces the rays sorted by TriangleAccel::coherent_order (the sort timed).
# Wall-clock Mrays/s (best of REPS) and, where the peer reports it, Mrays per CPU second (CPU
# time stays meaningful while other jobs share the cores). Logs: target/bench/incoherent_*.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PEERS_DIR=${PEERS_DIR:-$ROOT/../shared/bench/peers}
export PEERS_ROOT=${PEERS_ROOT:-$HOME/.cache/lambert-peers}
PY=$PEERS_ROOT/venv/bin/python
ROUNDS=${ROUNDS:-3}
REPS=${REPS:-3}
BIN=${BIN:-$ROOT/target/release/lambert}
MITSUBA=${MITSUBA:-1}
LOGS=$ROOT/target/bench
RES=$LOGS/incoherent_results.txt
mkdir -p "$LOGS"
: >"$RES"
EMBREE=$LOGS/incoherent_embree.py
cat >"$EMBREE" <<'PYEOF'
import os, sys, time
sys.path.insert(0, sys.argv[1])
import common
import numpy as np
from embreex import rtcore as rtc, rtcore_scene as rtcs
from embreex.mesh_construction import TriangleMesh
reps = int(sys.argv[2])
o, d = common.incoherent_rays()
for name in ("sphere_1m", "sphere_20k"):
    v, f = common.load_ply(name)
    dev = rtc.EmbreeDevice(); sc = rtcs.EmbreeScene(dev); TriangleMesh(sc, v, f)
    sc.run(o[:1].copy(), d[:1].copy())
    for what, kw in (("closest_hit", {}), ("any_hit", {"query": "OCCLUDED"})):
        sc.run(o, d, **kw)
        best = (1e9, 0.0)
        for _ in range(reps):
            w0, c0 = time.perf_counter(), time.process_time()
            ids = sc.run(o, d, **kw)
            w, c = time.perf_counter() - w0, time.process_time() - c0
            best = min(best, (w, c))
        print(f"RESULT embree {name} incoherent_{what} best_ms {1e3 * best[0]:.1f} cpu_ms {1e3 * best[1]:.1f} "
              f"Mrays_per_s_best {len(o) / best[0] / 1e6:.3f} Mrays_per_cpu_s {len(o) / best[1] / 1e6:.3f} "
              f"hits {int((ids >= 0).sum())}")
PYEOF
for round in $(seq 1 "$ROUNDS"); do
  echo "==> round $round: Embree"
  "$PY" "$EMBREE" "$PEERS_DIR" "$REPS" | sed "s/^RESULT/RESULT round $round/" | tee -a "$RES"
  echo "==> round $round: Lambert ($BIN)"
  for mesh in sphere_1m sphere_20k; do
    "$BIN" bench-trace --mesh "$mesh" --cases incoherent --builds 1 --reps "$REPS" 2>&1 \
      | grep '^RESULT' | sed "s/^RESULT/RESULT round $round/" | tee -a "$RES"
  done
  if [ "$MITSUBA" = 1 ]; then
    echo "==> round $round: Mitsuba"
    "$PY" "$PEERS_DIR/bench_mitsuba.py" --variants llvm_ad_rgb --cases incoherent_1m,incoherent_20k --reps "$REPS" 2>&1 \
      | grep '^RESULT' | sed "s/^RESULT/RESULT round $round/" | tee -a "$RES" || echo "bench_mitsuba.py failed"
  fi
done
python3 - "$RES" <<'PYEOF'
import statistics, sys
R = {}
for line in open(sys.argv[1]):
    w = line.split()
    if len(w) < 6 or w[0] != "RESULT" or "Mrays_per_s_best" not in w:
        continue
    rnd, who = int(w[2]), w[3]
    kv = {w[i]: w[i + 1] for i in range(len(w) - 1)}
    if who == "lambert":
        key = (who, w[5], w[6])
    elif who == "embree":
        key = (who, w[4], w[5])
    else:
        key = (who, w[5], "")
        if "cpu/wall" in kv and float(kv["cpu/wall"]) > 0:
            kv["Mrays_per_cpu_s"] = str(float(kv["Mrays_per_s_best"]) / float(kv["cpu/wall"]))
    R.setdefault(rnd, {})[key] = kv
def get(r, key, field):
    try:
        return float(R[r][key][field])
    except (KeyError, ValueError):
        return None
print("\nratio = Lambert Mrays/s / peer Mrays/s (one ratio per round: median [min .. max])")
for mesh, mcase in (("sphere_1m", "incoherent_1m"), ("sphere_20k", "incoherent_20k")):
    rows = [
        ("closest 1 thread vs Embree", ("lambert", mesh, "incoherent_closest_hit_1t"), ("embree", mesh, "incoherent_closest_hit")),
        ("any hit 1 thread vs Embree", ("lambert", mesh, "incoherent_occluded_1t"), ("embree", mesh, "incoherent_any_hit")),
        ("closest all cores vs Mitsuba", ("lambert", mesh, "incoherent_closest_hit_mt"), ("mitsuba", mcase, "")),
        ("sorted closest 1t vs Embree", ("lambert", mesh, "incoherent_closest_hit_sorted_1t"), ("embree", mesh, "incoherent_closest_hit")),
        ("sorted any hit 1t vs Embree", ("lambert", mesh, "incoherent_occluded_sorted_1t"), ("embree", mesh, "incoherent_any_hit")),
        ("sorted closest mt vs Mitsuba", ("lambert", mesh, "incoherent_closest_hit_sorted_mt"), ("mitsuba", mcase, "")),
    ]
    for what, lk, pk in rows:
        for field in ("Mrays_per_s_best", "Mrays_per_cpu_s"):
            rs, ls, ps = [], [], []
            for r in sorted(R):
                a, b = get(r, lk, field), get(r, pk, field)
                if a and b:
                    rs.append(a / b); ls.append(a); ps.append(b)
            if rs:
                print(f"{mesh:10s} {what:30s} {field:17s} lambert {statistics.median(ls):6.2f} peer {statistics.median(ps):6.2f} "
                      f"ratio {statistics.median(rs):.2f} [{min(rs):.2f} .. {max(rs):.2f}] ({len(rs)} rounds)")
PYEOF
