#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan), runs each for a
# bounded time, then replays every input in tests/fuzz/regressions/<target>/ through its
# target once. Exits 1 on any finding (crash, sanitizer report, undocumented exception,
# hang over 10 s, over 2 GB of memory) and prints the reproducer's path; 2 on bad usage.
#
#   scripts/fuzz.sh [--seconds N] [--build-dir DIR] [--targets a,b,...] [--no-fuzz]
#
#   --seconds N      fuzzing time per target (default 20); 0 skips fuzzing (= --no-fuzz)
#   --build-dir DIR  clang build directory (default build-fuzz under the repository root)
#   --targets LIST   comma-separated subset of the targets (default: all)
#   --no-fuzz        only build and replay the regression inputs
#
# The seed corpora in tests/fuzz/corpus/<target>/ are read, never written: inputs the
# fuzzer finds go to DIR/corpus/<target>/, reproducers to DIR/findings/<target>/, logs to
# DIR/logs/<target>.log.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
FUZZ_SECONDS=20
BUILD_DIR="$ROOT/build-fuzz"
ALL_TARGETS=(fuzz_render_request fuzz_scene_description fuzz_message_file fuzz_esri_ascii
             fuzz_png_heightmap fuzz_png_sidecar fuzz_xyz_soundings fuzz_obj fuzz_ply fuzz_off
             fuzz_scene_memory_estimate)
TARGETS=("${ALL_TARGETS[@]}")

usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --seconds needs a whole number of seconds" >&2; exit 2; }
               FUZZ_SECONDS="$2"; shift 2 ;;
    --build-dir) [[ $# -ge 2 ]] || usage; BUILD_DIR="$(realpath -m "$2")"; shift 2 ;;
    --targets) [[ $# -ge 2 ]] || usage; IFS=',' read -r -a TARGETS <<< "$2"; shift 2 ;;
    --no-fuzz) FUZZ_SECONDS=0; shift ;;
    -h|--help) usage ;;
    *) echo "fuzz.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
for target in "${TARGETS[@]}"; do
  [[ " ${ALL_TARGETS[*]} " == *" $target "* ]] || { echo "fuzz.sh: unknown target '$target' (known: ${ALL_TARGETS[*]})" >&2; exit 2; }
done

# Longest input per target: a few kilobytes reach every branch of these formats and keep
# the executions fast.
max_len() {
  case "$1" in
    fuzz_message_file) echo 8192 ;;
    fuzz_png_sidecar) echo 1024 ;;
    fuzz_render_request) echo 2048 ;;
    *) echo 4096 ;;
  esac
}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
if [[ ! -f "$BUILD_DIR/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S "$ROOT/tests/fuzz" -B "$BUILD_DIR" -G Ninja >/dev/null
fi
ninja -C "$BUILD_DIR" "${TARGETS[@]}"

# UBSan stops on its first report (the build also says -fno-sanitize-recover); leaks are
# findings too.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
LIMITS=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048)

mkdir -p "$BUILD_DIR/logs"
failures=()

report_artifacts() {  # target, log, marker (only artifacts newer than it are this run's)
  local target="$1" log="$2" marker="$3" found=0
  for artifact in "$BUILD_DIR/findings/$target"/{crash,timeout,oom,leak}-*; do
    [[ -e "$artifact" && "$artifact" -nt "$marker" ]] || continue
    echo "  reproducer: $artifact" >&2
    found=1
  done
  [[ $found -eq 1 ]] || echo "  (no reproducer written; see $log)" >&2
  grep -m3 -E "bathyray fuzz finding|ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|SUMMARY" "$log" | sed 's/^/  /' >&2 || true
  echo "  replay: $BUILD_DIR/$target <reproducer>" >&2
}

if [[ "$FUZZ_SECONDS" -gt 0 ]]; then
  for target in "${TARGETS[@]}"; do
    seeds="$ROOT/tests/fuzz/corpus/$target"
    work="$BUILD_DIR/corpus/$target"
    findings="$BUILD_DIR/findings/$target"
    log="$BUILD_DIR/logs/$target.log"
    mkdir -p "$work" "$findings"
    dict=()
    [[ -f "$ROOT/tests/fuzz/dict/$target.dict" ]] && dict=(-dict="$ROOT/tests/fuzz/dict/$target.dict")
    echo "fuzz.sh: $target for ${FUZZ_SECONDS} s" >&2
    marker="$findings/.started"
    touch "$marker"
    if "$BUILD_DIR/$target" -max_total_time="$FUZZ_SECONDS" -max_len="$(max_len "$target")" "${LIMITS[@]}" \
         "${dict[@]}" -artifact_prefix="$findings/" -print_final_stats=1 "$work" "$seeds" >"$log" 2>&1; then
      grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$log" | tr '\n' ' ' | sed 's/^/  /' >&2
      echo >&2
    else
      echo "fuzz.sh: FINDING in $target" >&2
      report_artifacts "$target" "$log" "$marker"
      failures+=("$target")
    fi
  done
fi

for target in "${TARGETS[@]}"; do
  regressions="$ROOT/tests/fuzz/regressions/$target"
  [[ -d "$regressions" ]] || continue
  for input in "$regressions"/*; do
    [[ -f "$input" ]] || continue
    log="$BUILD_DIR/logs/$target.regression.log"
    if ! "$BUILD_DIR/$target" "${LIMITS[@]}" "$input" >"$log" 2>&1; then
      echo "fuzz.sh: REGRESSION in $target: $input" >&2
      grep -m3 -E "bathyray fuzz finding|ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|SUMMARY" "$log" | sed 's/^/  /' >&2 || true
      echo "  replay: $BUILD_DIR/$target $input" >&2
      failures+=("$target:$(basename "$input")")
    fi
  done
done

if [[ ${#failures[@]} -gt 0 ]]; then
  echo "fuzz.sh: ${#failures[@]} finding(s): ${failures[*]}" >&2
  exit 1
fi
echo "fuzz.sh: no findings (${#TARGETS[@]} targets, ${FUZZ_SECONDS} s each, regression inputs replayed)" >&2
