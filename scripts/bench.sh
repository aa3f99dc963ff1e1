#!/usr/bin/env bash
# The benchmark suite in one command: builds Release, runs every workload with warm-up and
# repetitions next to its baselines, and writes a report.
#
#   scripts/bench.sh [--quick | --tiny] [--out DIR] [--bin-dir DIR]
#
#   (default)  terrains of 0.5 M, 2 M and 8 M triangles, 5 repetitions, 1 and 2 threads,
#              camera_bench at 10 frames per median under LP_NUM_THREADS=1 and 2,
#              plus the component benchmarks (echo_sounder, sonar, camera, dynamics,
#              internal sensors); about 10-15 minutes on 2 cores.
#   --quick    0.5 M triangles only, 3 repetitions, short component runs: under 2 minutes.
#   --tiny     a 51 k-triangle terrain, 2 repetitions, suite binaries only (ctest uses it).
#   --out DIR  write there (default bench/results/<host>-<date>, and bench/results/latest
#              is pointed at it).
#   --bin-dir DIR  use the bench binaries in DIR instead of building (scripts/build.sh).
#
# Writes DIR/raw/*.json (Google Benchmark JSON per binary run), DIR/raw/*.log,
# DIR/raw/manifest.tsv, DIR/machine.json, and via scripts/bench_report.py DIR/report.md,
# DIR/summary.json and DIR/plots/*.png. A binary that is not built or fails is reported as
# such; nothing is filled in for it.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
mode=full
out=""
bin_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) mode=quick ;;
    --tiny) mode=tiny ;;
    --out) out="${2:?--out needs a directory}"; shift ;;
    --out=*) out="${1#--out=}" ;;
    --bin-dir) bin_dir="${2:?--bin-dir needs a directory}"; shift ;;
    --bin-dir=*) bin_dir="${1#--bin-dir=}" ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

case "$mode" in
  full)  cells=501,1001,2001; reps=5; min_time=0.2;  warmup=0.1;  build_reps=3
         lp_list="1 2"; components=1; sonar_cells=2001; camera_frames=10; camera_limit=3600 ;;
  quick) cells=501;           reps=3; min_time=0.05; warmup=0.02; build_reps=1
         lp_list="2";   components=1; sonar_cells=1201; camera_frames=3; camera_limit=45 ;;
  tiny)  cells=161;           reps=2; min_time=0.01; warmup=0;    build_reps=1
         lp_list="1";   components=0 ;;
esac

if [ -z "$bin_dir" ]; then
  bash "$repo/scripts/build.sh"
  bin_dir="$repo/build/bench"
fi
bin_dir="$(cd "$bin_dir" && pwd)"

host="$(hostname -s 2>/dev/null || hostname)"
stamp="$(date +%Y%m%d-%H%M%S)"
link_latest=0
if [ -z "$out" ]; then
  out="$repo/bench/results/$host-$stamp"
  link_latest=1
fi
mkdir -p "$out/raw"
out="$(cd "$out" && pwd)"
manifest="$out/raw/manifest.tsv"
printf '# run\tbinary\tstatus\toutput\tnote\n' > "$manifest"
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
t_start=$(date +%s)

gb_flags=(--benchmark_repetitions="$reps" --benchmark_min_time="$min_time"
          --benchmark_min_warmup_time="$warmup" --benchmark_out_format=json)
suite_flags=(--cells="$cells" --threads=1,2 --build_repetitions="$build_reps")

# run ID BINARY NOTE [ENV=VALUE...] -- ARGS...: one Google Benchmark binary, JSON to raw/ID.json.
run() {
  local id="$1" binary="$2" note="$3"; shift 3
  local envs=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do envs+=("$1"); shift; done
  shift
  if [ ! -x "$bin_dir/$binary" ]; then
    printf '%s\t%s\tnot built\t\t%s\n' "$id" "$binary" "$note" >> "$manifest"
    echo "bench.sh: $id: $binary not built"
    return 0
  fi
  echo "bench.sh: $id ($binary${note:+, $note})"
  local rc=0
  env "${envs[@]}" timeout 3600 "$bin_dir/$binary" "$@" --benchmark_out="$out/raw/$id.json" \
    > "$out/raw/$id.log" 2>&1 || rc=$?
  if [ $rc -eq 0 ]; then
    printf '%s\t%s\tok\t%s\t%s\n' "$id" "$binary" "$id.json" "$note" >> "$manifest"
  else
    printf '%s\t%s\tfailed (exit %d)\t%s\t%s\n' "$id" "$binary" "$rc" "$id.log" "$note" >> "$manifest"
    echo "bench.sh: $id failed (exit $rc), see $out/raw/$id.log"
  fi
}

run acoustic_suite acoustic_suite_bench "" -- "${gb_flags[@]}" "${suite_flags[@]}"
run cgal_baseline cgal_baseline_bench "" -- "${gb_flags[@]}" "${suite_flags[@]}"
for lp in $lp_list; do
  run "raster_baseline_lp$lp" raster_baseline_bench "LP_NUM_THREADS=$lp" LP_NUM_THREADS="$lp" -- \
    "${gb_flags[@]}" --cells="$cells" --build_repetitions="$build_reps"
done

if [ "$components" = 1 ]; then
  comp_flags=(--benchmark_repetitions="$reps" --benchmark_min_time="$min_time"
              --benchmark_min_warmup_time="$warmup" --benchmark_out_format=json)
  run echo_sounder echo_sounder_bench "" -- "${comp_flags[@]}"
  run sonar sonar_bench "BATHYRAY_BENCH_CELLS=$sonar_cells" BATHYRAY_BENCH_CELLS="$sonar_cells" -- \
    "${comp_flags[@]}"
  run imaging_sonar imaging_sonar_bench "BATHYRAY_BENCH_CELLS=$sonar_cells" \
    BATHYRAY_BENCH_CELLS="$sonar_cells" -- "${comp_flags[@]}"
  run dynamics dynamics_bench "" -- "${comp_flags[@]}"
  run internal_sensors internal_sensors_bench "" -- "${comp_flags[@]}"
  # camera_bench prints its own table of medians (not Google Benchmark).
  for lp in $lp_list; do
    id="camera_lp$lp"
    if [ ! -x "$bin_dir/camera_bench" ]; then
      printf '%s\tcamera_bench\tnot built\t\tLP_NUM_THREADS=%s\n' "$id" "$lp" >> "$manifest"
      echo "bench.sh: camera: not built"
      continue
    fi
    echo "bench.sh: $id (camera_bench, LP_NUM_THREADS=$lp)"
    rc=0
    # Its terrains are fixed (0.5 M, then 8 M triangles); --quick keeps what it printed
    # within camera_limit seconds.
    LP_NUM_THREADS="$lp" BATHYRAY_CAMERA_BENCH_FRAMES="$camera_frames" timeout "$camera_limit" \
      "$bin_dir/camera_bench" > "$out/raw/$id.txt" 2>&1 || rc=$?
    if [ $rc -eq 0 ]; then status=ok
    elif [ $rc -eq 124 ]; then status="partial (stopped after ${camera_limit} s)"
    else status="failed (exit $rc)"; fi
    printf '%s\tcamera_bench\t%s\t%s\tLP_NUM_THREADS=%s\n' "$id" "$status" "$id.txt" "$lp" >> "$manifest"
  done
else
  for b in echo_sounder_bench sonar_bench imaging_sonar_bench dynamics_bench internal_sensors_bench camera_bench; do
    printf '%s\t%s\tskipped (--%s)\t\t\n' "${b%_bench}" "$b" "$mode" >> "$manifest"
  done
fi

load_after="$(cut -d' ' -f1-3 /proc/loadavg)"
commit="$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ -n "$(git -C "$repo" status --porcelain 2>/dev/null | head -1)" ]; then commit="$commit+dirty"; fi
python3 - "$out/machine.json" <<EOF
import json, os, platform, sys
cpu = "?"
with open("/proc/cpuinfo") as f:
    for line in f:
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip(); break
mem_kb = 0
with open("/proc/meminfo") as f:
    for line in f:
        if line.startswith("MemTotal:"):
            mem_kb = int(line.split()[1]); break
json.dump({
    "host": "$host", "date": "$(date -u +%Y-%m-%dT%H:%M:%SZ)", "commit": "$commit",
    "mode": "$mode", "cpu_model": cpu, "cores": os.cpu_count(),
    "memory_gib": round(mem_kb / 1048576, 1), "kernel": platform.release(),
    "load_average_before": [float(x) for x in "$load_before".split()],
    "load_average_after": [float(x) for x in "$load_after".split()],
    "wall_time_s": $(( $(date +%s) - t_start )),
    "settings": {"cells": "$cells", "repetitions": $reps, "min_time_s": $min_time,
                 "warmup_s": $warmup, "llvmpipe_threads": "$lp_list"},
}, open(sys.argv[1], "w"), indent=1)
EOF

python3 "$repo/scripts/bench_report.py" "$out" --mode "$mode"
if [ "$link_latest" = 1 ]; then
  ln -sfn "$(basename "$out")" "$repo/bench/results/latest"
fi
echo "bench.sh: report in $out/report.md ($(( $(date +%s) - t_start )) s)"
