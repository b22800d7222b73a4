#!/usr/bin/env bash
# Direct lighting of the peers' sphere meshes against Mitsuba 3 (llvm_ad_rgb, all cores),
# ALTERNATING in one run, ROUNDS times: sphere_1m and sphere_20k (PLY, vertex normals), diffuse
# 0.8, one directional light (Mitsuba irradiance 3 = Lambert intensity 3/π, see
# `Light::Directional`), the peers' camera, 1920 × 1080, 1 spp, box filter: one primary ray
# and one shadow ray per pixel that hits. Mitsuba's `direct` integrator (emitter_samples 1,
# bsdf_samples 0) against Lambert's Whitted tracer (`raytrace`, max_depth 0) and path tracer
# (`path`, max_depth 0); render times only (scene load and BVH build excluded on both sides).
# Prints each side's best time per round, the median ratio, and the mean colour of each image
# (they agree to a few 10⁻⁴: same lighting, different pixel positions and normals' interpolation).
#
#   ROUNDS=3 bash scripts/bench_direct.sh          # BIN=target/release/lambert by default
#
# Needs the peers' venv and inputs (../shared/bench/peers/setup.sh, make_inputs.py); skips
# with a message without them.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PEERS_DIR=${PEERS_DIR:-$ROOT/../shared/bench/peers}
export PEERS_ROOT=${PEERS_ROOT:-$HOME/.cache/lambert-peers}
PY=$PEERS_ROOT/venv/bin/python
ROUNDS=${ROUNDS:-3}
BIN=${BIN:-$ROOT/target/release/lambert}
LOGS=$ROOT/target/bench
mkdir -p "$LOGS"
if [ ! -x "$PY" ] || ! "$PY" -c "import mitsuba" 2>/dev/null || [ ! -f "$PEERS_ROOT/inputs/sphere_1m.ply" ]; then
    echo "bench_direct: no Mitsuba or inputs in $PEERS_ROOT (run $PEERS_DIR/setup.sh and make_inputs.py); skipped"
    exit 0
fi
[ -x "$BIN" ] || cargo build --release -p lambert-cli
lscpu | grep -E "Model name|^CPU\(s\)" || true
for mesh in sphere_1m sphere_20k; do
    # The scene lives next to the mesh (scene files may only name files below their folder).
    cat >"$PEERS_ROOT/inputs/lambert_${mesh}_direct.toml" <<EOF
[render]
width = 1920
height = 1080
spp = 1
max_depth = 0
[[camera]]
eye = [0, 0, 3]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov_deg = 45
near = 0.01
far = 100
[[material]]
name = "matte"
diffuse = 0.8
ambient = 0
specular = 0
shading = "phong"
[[light]]
type = "directional"
direction = [-1, -1, -1]
intensity = 0.954929658551372
[[object]]
mesh = "${mesh}.ply"
material = "matte"
EOF
done
: >"$LOGS/direct_times.txt"
for r in $(seq 1 "$ROUNDS"); do
    "$PY" "$PEERS_DIR/bench_mitsuba.py" --variants llvm_ad_rgb --cases sphere_1m_direct,sphere_20k_direct --reps 3 \
        >"$LOGS/direct_mitsuba_$r.log" 2>&1
    for mesh in sphere_1m sphere_20k; do
        line=$(grep "RESULT mitsuba llvm_ad_rgb ${mesh}_direct " "$LOGS/direct_mitsuba_$r.log")
        ms=$(echo "$line" | sed 's/.*render_best_ms \([0-9.]*\).*/\1/')
        mean=$(echo "$line" | sed 's/.*mean_rgb \[\([^]]*\)\].*/\1/' | tr -d ' ')
        echo "$r mitsuba $mesh $ms $mean" >>"$LOGS/direct_times.txt"
        for renderer in raytrace path; do
            best=""
            for rep in 1 2 3; do
                out="$LOGS/lambert_${mesh}_direct_$renderer.exr"
                ms=$("$BIN" render "$PEERS_ROOT/inputs/lambert_${mesh}_direct.toml" --renderer $renderer -o "$out" --stats 2>&1 \
                    | grep "trace and shade ms" | sed 's/.*: *//')
                best=$("$PY" -c "print(min(float(x) for x in '$best $ms'.split()))")
            done
            mean=$("$PY" -c "
import mitsuba as mi, numpy as np
mi.set_variant('scalar_rgb')
a = np.array(mi.Bitmap('$out'))[..., :3]
print(','.join(f'{v:.5f}' for v in a.reshape(-1, 3).mean(0)))")
            echo "$r lambert-$renderer $mesh $best $mean" >>"$LOGS/direct_times.txt"
        done
    done
done
"$PY" - "$LOGS/direct_times.txt" <<'PYEOF'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
for mesh in ("sphere_1m", "sphere_20k"):
    m = [float(r[3]) for r in rows if r[1] == "mitsuba" and r[2] == mesh]
    mm = [r[4] for r in rows if r[1] == "mitsuba" and r[2] == mesh][-1]
    for who in ("lambert-raytrace", "lambert-path"):
        l = [float(r[3]) for r in rows if r[1] == who and r[2] == mesh]
        lm = [r[4] for r in rows if r[1] == who and r[2] == mesh][-1]
        ratios = [a / b for a, b in zip(l, m)]
        print(f"{mesh} direct 1080p 1 spp: {who} {statistics.median(l):.0f} ms, Mitsuba {statistics.median(m):.0f} ms, "
              f"Lambert/Mitsuba median {statistics.median(ratios):.2f} (range {min(ratios):.2f}-{max(ratios):.2f}); "
              f"mean colour Lambert {lm} Mitsuba {mm}")
PYEOF
