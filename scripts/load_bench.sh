#!/usr/bin/env bash
# The render farm's two comparisons (issue 6), medians of REPS repetitions run interleaved
# (A B C D, A B C D, ...) so that drift in the machine's load affects all alike:
#   (a) gRPC overhead: side-scan, 2 threads both ways: --direct (2 render threads, no
#       gRPC) vs --spawn-servers 1 --server-threads 2 (2 streams x window W, loopback);
#       overhead = 1 - fps_grpc / fps_direct (goal < 10 %). Also per CPU second (server
#       plus client processes), which does not depend on the cores the scheduler granted
#       on a shared machine: 1 - (frames/CPU s)_grpc / (frames/CPU s)_direct.
#   (b) scale-out: --spawn-servers 1 --server-threads 1 vs --spawn-servers 2
#       --server-threads 1, 4 streams x window W of side-scan; ratio fps_2 / fps_1
#       (goal >= 1.8).
# Usage: scripts/load_bench.sh [--build DIR] [--seconds S] [--warmup S] [--reps N]
#        [--cells N] [--window W] [--render-server PATH] [--out DIR]
# Writes DIR/<case>_<rep>.json (load_bench's schema) and DIR/summary.json.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
seconds=10
warmup=2
reps=3
cells=1001
window=4
render_server=""
out=$root/out/load_bench
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --cells) cells=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    --render-server) render_server=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "load_bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
load_bench=$build/bench/load_bench
[ -x "$load_bench" ] || { echo "load_bench.sh: $load_bench not built (ninja -C $build load_bench)" >&2; exit 2; }
[ -n "$render_server" ] || render_server=$build/render_server/render_server
[ -x "$render_server" ] || { echo "load_bench.sh: $render_server not built" >&2; exit 2; }
mkdir -p "$out"

common=(--seconds "$seconds" --warmup "$warmup" --cells "$cells" --sensor sss)
spawn=(--render-server "$render_server")
run() {  # name, args...
  local name=$1; shift
  echo "== $name"
  "$load_bench" "${common[@]}" "$@" --json "$out/$name.json"
}
for rep in $(seq 1 "$reps"); do
  run "a_direct_$rep" --direct --streams 2
  run "a_grpc_$rep" --spawn-servers 1 --server-threads 2 --streams 2 --window "$window" "${spawn[@]}"
  run "b_one_$rep" --spawn-servers 1 --server-threads 1 --streams 4 --window "$window" "${spawn[@]}"
  run "b_two_$rep" --spawn-servers 2 --server-threads 1 --streams 4 --window "$window" "${spawn[@]}"
done

python3 - "$out" "$reps" <<'EOF'
import json, statistics, sys
out, reps = sys.argv[1], int(sys.argv[2])
def load(case):
    return [json.load(open(f"{out}/{case}_{r}.json")) for r in range(1, reps + 1)]
def med(runs, f):
    return statistics.median(f(r) for r in runs)
fps = lambda r: r["total"]["fps"]
p50 = lambda r: r["sensors"]["sss"]["latency_ms"]["p50"]
server_cpu = lambda r: sum(s["cpu_window_s"] for s in r["servers"]) / r["seconds"]
client_cpu = lambda r: r["client_cpu_s"]["window"] / r["seconds"]
per_cpu = lambda r: fps(r) / (server_cpu(r) + client_cpu(r))
cases = {c: load(c) for c in ("a_direct", "a_grpc", "b_one", "b_two")}
errors = sum(r["total"]["error_count"] for runs in cases.values() for r in runs)
summary = {"reps": reps, "errors": errors, "cases": {}}
for c, runs in cases.items():
    summary["cases"][c] = {
        "fps": [fps(r) for r in runs], "fps_median": med(runs, fps),
        "p50_ms_median": med(runs, p50),
        "server_cores_median": med(runs, server_cpu),
        "client_cores_median": med(runs, client_cpu),
        "frames_per_cpu_s_median": med(runs, per_cpu),
        "rss_end_mib": [[s["rss_end_bytes"] / 2**20 for s in r["servers"]] for r in runs]}
s = summary["cases"]
overhead = 1.0 - s["a_grpc"]["fps_median"] / s["a_direct"]["fps_median"]
ratio = s["b_two"]["fps_median"] / s["b_one"]["fps_median"]
cpu_overhead = 1.0 - s["a_grpc"]["frames_per_cpu_s_median"] / s["a_direct"]["frames_per_cpu_s_median"]
# Runs next to each other in time see about the same machine load: ratios per repetition.
paired_overhead = statistics.median(1.0 - fps(g) / fps(d) for g, d in zip(cases["a_grpc"], cases["a_direct"]))
paired_ratio = statistics.median(fps(t) / fps(o) for t, o in zip(cases["b_two"], cases["b_one"]))
summary["overhead"] = overhead
summary["paired_overhead"] = paired_overhead
summary["paired_scale_out_ratio"] = paired_ratio
summary["cpu_overhead"] = cpu_overhead
summary["scale_out_ratio"] = ratio
json.dump(summary, open(f"{out}/summary.json", "w"), indent=2)
print()
print(f"medians of {reps}, side-scan sidescan_2x2048_75m")
print(f"  {'case':9s} {'frames/s':>8s} {'p50 ms':>7s} {'server':>6s} {'client':>6s} {'frames/CPU s':>12s}   frames/s per run")
for c in s:
    v = s[c]
    print(f"  {c:9s} {v['fps_median']:8.1f} {v['p50_ms_median']:7.2f} {v['server_cores_median']:6.2f} "
          f"{v['client_cores_median']:6.2f} {v['frames_per_cpu_s_median']:12.1f}   "
          f"{', '.join(f'{x:.1f}' for x in v['fps'])}")
print("  (server, client: cores busy in the window)")
print(f"(a) gRPC overhead 1 - fps_grpc/fps_direct = {100 * overhead:.1f} %  (goal < 10 %); "
      f"per CPU second {100 * cpu_overhead:.1f} %; median of per-repetition ratios {100 * paired_overhead:.1f} %")
print(f"(b) scale-out fps(2 servers x 1 thread) / fps(1 x 1) = {ratio:.2f}x  (goal >= 1.8x); "
      f"median of per-repetition ratios {paired_ratio:.2f}x")
if errors:
    print(f"{errors} requests failed")
    sys.exit(1)
EOF
