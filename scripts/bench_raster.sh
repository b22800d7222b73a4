#!/usr/bin/env bash
# Rasterizer benchmark beside Mesa llvmpipe, measured in ONE run on THIS machine (absolute times
# drift between machines; compare the ratios).
#
#   bash scripts/bench_raster.sh            # FRAMES=10 by default
#   FRAMES=5 bash scripts/bench_raster.sh
#
# 1. bash ../shared/bench/peers/setup.sh     (peers venv + deterministic inputs in $PEERS_ROOT)
# 2. cargo build --release -p lambert-cli
# 3. llvmpipe: bench_gl.py --meshes sphere_1m,sphere_20k --threads default (Blinn-Phong, 1080p:
#    no culling, back-face culling, and a 2048² shadow map from the directional light), and
#    scripts/bench_gl_textured.py (the same with a 2048² RGBA8 texture, spherical mapping per
#    fragment, GL_LINEAR_MIPMAP_LINEAR)
# 4. lambert bench for sphere_1m and sphere_20k: with and without back-face culling, textured
#    (--texture: the same texture and mapping, trilinear) with and without culling, and with a
#    2048² shadow map; and the Stanford dragon (871,414 triangles,
#    ../shared/assets/.../dragon_vrip.ply.gz) framed like them
# 5. load times: Lambert's OBJ load of inputs/sphere_1m.obj vs trimesh.load (best of 3 each)
# 6. a summary with the ratios Lambert / llvmpipe (< 1 = Lambert faster)
# Logs go to target/bench/. Without ../shared the peers are skipped (Lambert figures only).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PEERS_DIR=${PEERS_DIR:-$ROOT/../shared/bench/peers}
ASSETS=${ASSETS:-$ROOT/../shared/assets}
export PEERS_ROOT=${PEERS_ROOT:-$HOME/.cache/lambert-peers}
FRAMES=${FRAMES:-10}
LOGS=$ROOT/target/bench
BIN=$ROOT/target/release/lambert
mkdir -p "$LOGS"
: >"$LOGS/results.txt"
: >"$LOGS/lambert.log"

HAVE_PEERS=1
if [ ! -d "$PEERS_DIR" ]; then
  echo "bench_raster: $PEERS_DIR is absent: skipping llvmpipe and trimesh (Lambert figures only)"
  HAVE_PEERS=0
fi

if [ "$HAVE_PEERS" = 1 ]; then
  echo "==> peers setup ($PEERS_ROOT)"
  bash "$PEERS_DIR/setup.sh"
fi

echo "==> cargo build --release -p lambert-cli"
cargo build --release -p lambert-cli

# ---- llvmpipe
if [ "$HAVE_PEERS" = 1 ]; then
  echo "==> llvmpipe (bench_gl.py, $FRAMES frames)"
  "$PEERS_ROOT/venv/bin/python" "$PEERS_DIR/bench_gl.py" --meshes sphere_1m,sphere_20k --threads default \
    --frames "$FRAMES" | tee "$LOGS/gl.log"
  grep '^RESULT' "$LOGS/gl.log" >>"$LOGS/results.txt" || true
  echo "==> llvmpipe textured (bench_gl_textured.py, $FRAMES frames)"
  PEERS_DIR=$PEERS_DIR "$PEERS_ROOT/venv/bin/python" "$ROOT/scripts/bench_gl_textured.py" --meshes sphere_1m,sphere_20k \
    --frames "$FRAMES" | tee "$LOGS/gl_textured.log"
  grep '^RESULT' "$LOGS/gl_textured.log" >>"$LOGS/results.txt" || true
fi

# ---- Lambert
echo "==> lambert bench ($FRAMES frames)"
for mesh in sphere_1m sphere_20k; do
  for variant in "" "--cull" "--texture" "--texture --cull" "--set shadow_maps=true --set shadow_map_size=2048"; do
    # shellcheck disable=SC2086  # $variant is a list of flags
    "$BIN" bench --mesh "$mesh" --frames "$FRAMES" $variant | tee -a "$LOGS/lambert.log"
  done
done
DRAGON=$ASSETS/meshes/stanford-dragon/dragon_vrip.ply.gz
if [ -f "$DRAGON" ]; then
  "$BIN" bench --mesh "$DRAGON" --frames "$FRAMES" | tee -a "$LOGS/lambert.log"
  "$BIN" bench --mesh "$DRAGON" --frames "$FRAMES" --cull | grep -v '^RESULT lambert load' | tee -a "$LOGS/lambert.log"
else
  echo "bench_raster: $DRAGON is absent: no dragon figures"
fi
grep '^RESULT' "$LOGS/lambert.log" >>"$LOGS/results.txt" || true

# ---- load times: Lambert's OBJ loader vs trimesh
OBJ=$PEERS_ROOT/inputs/sphere_1m.obj
if [ "$HAVE_PEERS" = 1 ] && [ -f "$OBJ" ]; then
  echo "==> load $OBJ: Lambert vs trimesh (best of 3)"
  "$BIN" bench --mesh "$OBJ" --load-only --load-repeats 3 | tee -a "$LOGS/results.txt"
  "$PEERS_ROOT/venv/bin/python" - "$OBJ" <<'PY' | tee -a "$LOGS/results.txt"
import os, sys, time
import trimesh
best = float("inf")
for _ in range(3):
    t = time.perf_counter()
    m = trimesh.load(sys.argv[1])
    best = min(best, time.perf_counter() - t)
print(f"RESULT trimesh load {os.path.basename(sys.argv[1])} ms {1e3 * best:.1f} "
      f"tris {len(m.faces)} trimesh {trimesh.__version__}")
PY
fi

# ---- summary
echo
echo "==> summary (target/bench/results.txt)"
python3 - "$LOGS/results.txt" <<'PY'
import sys
gl, lam, load = {}, {}, {}
GL_CONFIGS = {"blinnphong": "nocull", "blinnphong_cullback": "cull", "blinnphong_shadow": "shadow",
              "textured": "textured", "textured_cullback": "textured_cull"}
for line in open(sys.argv[1]):
    w = line.split()
    if len(w) < 4 or w[0] != "RESULT":
        continue
    kv = {w[i]: w[i + 1] for i in range(len(w) - 1)}
    if w[1] == "gl" and "best_ms" in kv and w[4] in GL_CONFIGS:
        gl[(w[3], GL_CONFIGS[w[4]])] = (float(kv["best_ms"]), float(kv["median_ms"]))
    elif w[1] == "lambert" and w[2] == "raster":
        # RESULT lambert raster <mesh> <cull|nocull> [textured] [shadow] best_ms ...
        words = w[5:w.index("best_ms")]
        config = "cull" if w[4] == "cull" else "nocull"
        if "textured" in words:
            config = "textured_cull" if w[4] == "cull" else "textured"
        elif "shadow" in words:
            config = "shadow" if w[4] == "nocull" else "shadow_cull"
        elif words:
            config += "_" + "_".join(words)
        lam[(w[3], config)] = (float(kv["best_ms"]), float(kv["median_ms"]), int(kv["tris"]))
    elif w[2] == "load":
        load[(w[1], w[3])] = float(kv["ms"])
print(f"{'mesh':<22}{'frame':<15}{'tris':>9}{'lambert best/med ms':>22}{'llvmpipe best/med ms':>22}{'ratio best':>12}{'ratio med':>11}")
for (mesh, config), (b, m, tris) in lam.items():
    g = gl.get((mesh, config))
    row = f"{mesh:<22}{config:<15}{tris:>9}{b:>12.1f} /{m:>8.1f}"
    if g:
        row += f"{g[0]:>12.1f} /{g[1]:>8.1f}{b / g[0]:>12.2f}{m / g[1]:>11.2f}"
    else:
        row += f"{'-':>22}"
    print(row)
for (who, f), ms in sorted(load.items()):
    print(f"load {f}: {who} {ms:.1f} ms")
obj = [f for (who, f) in load if who == "trimesh"]
for f in obj:
    if ("lambert", f) in load:
        print(f"load ratio lambert/trimesh {f}: {load[('lambert', f)] / load[('trimesh', f)]:.2f}")
print("ratios are Lambert / llvmpipe (below 1: Lambert faster), same machine, same run")
PY
