#!/usr/bin/env bash
# Fuzzes every parser (issue 9) for a bounded time, one target after another, one process at
# a time, and prints a summary. Needs the nightly toolchain and cargo-fuzz
# (`cargo install cargo-fuzz`).
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default: 600 s, every target)
#   FUZZ_RUNS=10000000 bash scripts/fuzz.sh 3600               (stop each target at 10 M executions)
# Each target runs with a memory limit (RSS and single allocations 2 GiB), a per-input timeout
# (10 s) and a length limit; it starts from its committed seeds (fuzz/seeds/<target>) and its
# working corpus (fuzz/corpus/<target>, gitignored, kept between runs). Crashes, timeouts and
# out-of-memory inputs are written to fuzz/artifacts/<target>/; the script exits non-zero when
# any appears. Minimize one with `cargo +nightly fuzz tmin -s none <target> <file>`, fix the
# cause, and add it to fuzz/regressions/<target>/ (replayed by `cargo test -p lambert-fuzz`).
# Logs: $FUZZ_LOG_DIR (default /tmp/fuzz-logs)/<target>.log.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-600}
shift || true
ALL=(obj ply ply_gz gltf glb scene texture settings)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")
LOGS=${FUZZ_LOG_DIR:-/tmp/fuzz-logs}
mkdir -p "$LOGS"
LOGS=$(cd "$LOGS" && pwd)
mkdir -p "$LOGS"

# Longest input per target: enough for the seeds, small enough to keep executions fast (256
# bytes of settings are a dozen `--set` assignments).
max_len() {
    case $1 in
        settings) echo 256 ;;
        ply_gz) echo 4096 ;;
        gltf | glb) echo 16384 ;;
        *) echo 8192 ;;
    esac
}

# The code is safe Rust (unsafe_code = deny) with pure-Rust dependencies: AddressSanitizer
# would find nothing more and halves the speed, so the targets are built without it
# (-s none), optimized (-O), with debug assertions and overflow checks set by the profile in
# fuzz/Cargo.toml (on for every crate but zune-jpeg, whose release arithmetic wraps; see
# there).
# The binaries are copied before running, so edits and rebuilds during a run change nothing.
(cd fuzz && cargo +nightly fuzz build -O -s none)
BIN="fuzz/target/$(rustc +nightly -vV | sed -n 's/^host: //p')/release"
mkdir -p "$LOGS/bin"
for t in "${TARGETS[@]}"; do cp "$BIN/$t" "$LOGS/bin/$t"; done
# Decoded images are limited to 4 Mpixel (64 MiB of float texels) instead of the default
# 64 Mpixel, and to 64 kpixel for the texture target: a few hundred bytes of JPEG or PNG can
# declare the default's 1 GiB, which is allowed and correct, but libFuzzer counts the
# process's peak RSS across millions of inputs, and such decodes (and their MIP pyramids)
# would take most of the run's time without reaching code that smaller images do not. The
# limit's check itself is exercised all the same (every larger header is refused before
# decoding). LAMBERT_MAX_IMAGE_PIXELS, when set, overrides both.
max_pixels() {
    case $1 in
        texture) echo "${LAMBERT_MAX_IMAGE_PIXELS:-65536}" ;;
        *) echo "${LAMBERT_MAX_IMAGE_PIXELS:-4194304}" ;;
    esac
}
# Displacement mapping may add 2¹⁸ triangles per scene instead of 2²⁴ (for the same reason:
# a scene file of a few hundred bytes may ask for the default's 16 million, which is allowed;
# the budget's check runs all the same). LAMBERT_MAX_DISPLACED_TRIANGLES, when set, overrides.
# The harness writes each input to files in the temporary directory: keep them in memory.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi

commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- crates fuzz || echo "+dirty")
printf '%-10s %14s %8s %10s %8s %8s %8s %8s\n' target executions seconds exec/s rss_mb crashes timeouts ooms >"$LOGS/summary.txt"
failed=0
for t in "${TARGETS[@]}"; do
    mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
    log="$LOGS/$t.log"
    echo "==> fuzzing $t for ${SECONDS_PER_TARGET}s (log: $log)"
    start=$SECONDS
    (cd fuzz && LAMBERT_MAX_IMAGE_PIXELS=$(max_pixels "$t") LAMBERT_MAX_DISPLACED_TRIANGLES=${LAMBERT_MAX_DISPLACED_TRIANGLES:-262144} "$LOGS/bin/$t" -artifact_prefix="artifacts/$t/" "corpus/$t" "seeds/$t" \
        -dict="dict/$t.dict" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
        -timeout=10 -max_len="$(max_len "$t")" ${FUZZ_RUNS:+-runs="$FUZZ_RUNS"} -print_final_stats=1) >"$log" 2>&1 || true
    elapsed=$((SECONDS - start))
    # The harness's per-process folders (lambert-fuzz-<pid>) of processes that have ended.
    for d in "${TMPDIR:-/tmp}"/lambert-fuzz-*; do
        if [ -d "$d" ] && ! kill -0 "${d##*-}" 2>/dev/null; then rm -rf "$d"; fi
    done
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
    rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo '?')
    crashes=$(grep -c 'Test unit written to .*/crash-' "$log" || true)
    timeouts=$(grep -c 'Test unit written to .*/timeout-' "$log" || true)
    ooms=$(grep -c 'Test unit written to .*/oom-' "$log" || true)
    # A run that stopped without its final statistics died some other way.
    if [ -z "$execs" ] || ! grep -q 'stat::number_of_executed_units' "$log"; then crashes=$((crashes + 1)); execs=0; fi
    rate=$((execs / (elapsed > 0 ? elapsed : 1)))
    printf '%-10s %14s %8s %10s %8s %8s %8s %8s\n' "$t" "$execs" "$elapsed" "$rate" "$rss" "$crashes" "$timeouts" "$ooms" \
        | tee -a "$LOGS/summary.txt"
    if [ $((crashes + timeouts + ooms)) -ne 0 ]; then
        failed=1
        grep 'Test unit written to' "$log" || tail -30 "$log"
    fi
done
echo
echo "commit $commit, $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(date -u +%Y-%m-%dT%H:%MZ)"
cat "$LOGS/summary.txt"
[ $failed -eq 0 ] || { echo "fuzz.sh: findings in fuzz/artifacts/ (see the logs)"; exit 1; }
