#!/usr/bin/env bash
# Soak: one render_server under 8 streams x window 4 of side-scan and multibeam for about
# 40 s (load_bench), its VmRSS sampled from /proc/PID/status every second. Fails when
# any request errored (load_bench exits non-zero, or its JSON counts errors) or when,
# after the warm-up (the first third of the samples), RSS rises more than
# max(8 MiB, 5 %) above the warm-up level (the highest sample of the first third):
# a leak of one side-scan result per frame would add ~3 MiB/s here.
# Usage: soak.sh RENDER_SERVER LOAD_BENCH   (env SOAK_SECONDS, default 36 measured s)
set -euo pipefail
render_server=$1
load_bench=$2
seconds=${SOAK_SECONDS:-36}
work=$(mktemp -d)
server_pid=""
bench_pid=""
cleanup() {
  if [ -n "$bench_pid" ]; then kill "$bench_pid" 2>/dev/null || true; wait "$bench_pid" 2>/dev/null || true; fi
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$render_server" --listen 127.0.0.1:0 --port-file "$work/port" --threads 2 >"$work/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 200); do [ -s "$work/port" ] && break; sleep 0.05; done
[ -s "$work/port" ] || { echo "render_server did not start"; cat "$work/server.log"; exit 1; }
port=$(cat "$work/port")

rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$server_pid/status"; }

"$load_bench" --server "127.0.0.1:$port" --streams 8 --window 4 --sensor sss,mbes \
  --seconds "$seconds" --warmup 2 --cells 501 --json "$work/soak.json" >"$work/bench.out" 2>&1 &
bench_pid=$!
samples=()
while kill -0 "$bench_pid" 2>/dev/null; do
  kill -0 "$server_pid" 2>/dev/null || { echo "render_server died during the soak"; cat "$work/server.log"; exit 1; }
  samples+=("$(rss_kib)")
  sleep 1
done
bench_rc=0
wait "$bench_pid" || bench_rc=$?
bench_pid=""
cat "$work/bench.out"

n=${#samples[@]}
echo "VmRSS samples (KiB, 1 s apart, $n): ${samples[*]}"
[ "$n" -ge 9 ] || { echo "too few RSS samples ($n): load_bench ended early"; exit 1; }
third=$((n / 3))
level=0
for ((i = 0; i < third; i++)); do [ "${samples[i]}" -gt "$level" ] && level=${samples[i]}; done
allowed=$((level / 20))
[ "$allowed" -lt 8192 ] && allowed=8192
peak=0
for ((i = third; i < n; i++)); do [ "${samples[i]}" -gt "$peak" ] && peak=${samples[i]}; done
growth=$((peak - level))
echo "warm-up level ${level} KiB (max of the first $third samples), later peak ${peak} KiB," \
  "growth ${growth} KiB, allowed ${allowed} KiB"

[ "$bench_rc" -eq 0 ] || { echo "load_bench failed (exit $bench_rc): requests errored"; cat "$work/server.log"; exit 1; }
python3 - "$work/soak.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
errors = r["total"]["error_count"]
frames = {name: s["frames"] for name, s in r["sensors"].items()}
lost = {name: s["sent"] - s["received"] for name, s in r["sensors"].items()}
print("frames", frames, "errors", errors, "unanswered", lost, "stream errors", r["stream_errors"])
if errors != 0 or r["stream_errors"] or any(v != 0 for v in lost.values()):
    sys.exit("requests errored or went unanswered")
if any(v == 0 for v in frames.values()):
    sys.exit("a sensor rendered no frames in the window")
EOF
[ "$growth" -le "$allowed" ] || { echo "RSS grew ${growth} KiB after warm-up (allowed ${allowed} KiB)"; exit 1; }
kill -0 "$server_pid"
echo "soak: passed"
