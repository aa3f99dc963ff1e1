#!/usr/bin/env bash
# End to end, the render farm: three render_server processes on loopback ports, one
# dynamics_client run of the REMUS survey (side-scan, DVL, ...) spread over all three,
# and one of them killed with SIGKILL part-way. The run must finish with every frame
# exactly once and outputs byte-identical to a run against a single server. Then the
# killed server is restarted and must take work again (its metrics count frames).
set -euo pipefail
render_server=$1
dynamics_client=$2
source_dir=$3
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

start_server() {  # name -> sets port_<name>, pid_<name>
  local name=$1
  rm -f "$work/$name.port" "$work/$name.mport"
  "$render_server" --listen 127.0.0.1:0 --port-file "$work/$name.port" --threads 1 \
    --metrics-port 0 >"$work/$name.log" 2>&1 &
  local pid=$!
  pids+=("$pid")
  for _ in $(seq 1 200); do [ -s "$work/$name.port" ] && break; sleep 0.05; done
  [ -s "$work/$name.port" ] || { echo "render_server $name did not start"; cat "$work/$name.log"; exit 1; }
  eval "port_$name=$(cat "$work/$name.port")"
  eval "pid_$name=$pid"
}

start_server a
start_server b
start_server c
servers="127.0.0.1:$port_a,127.0.0.1:$port_b,127.0.0.1:$port_c"
scenario="$source_dir/dynamics_client/scenarios/remus_survey.yaml"

# Reference: the same scenario against one server.
"$dynamics_client" run --scenario "$scenario" --server "127.0.0.1:$port_a" --out "$work/single" \
  >"$work/single.txt"

# The farm run; server b is killed once the run has written a few side-scan pings.
"$dynamics_client" run --scenario "$scenario" --server "$servers" --out "$work/farm" \
  >"$work/farm.txt" 2>&1 &
client=$!
for _ in $(seq 1 600); do
  if [ -s "$work/farm/sensors/sidescan.csv" ] && [ "$(wc -l <"$work/farm/sensors/sidescan.csv")" -gt 400 ]; then break; fi
  sleep 0.05
done
kill -9 "$pid_b"
echo "killed server b (pid $pid_b) after $(wc -l <"$work/farm/sensors/sidescan.csv") side-scan rows"
wait "$client" || { echo "farm run failed"; cat "$work/farm.txt"; exit 1; }
cat "$work/farm.txt"
diff -r "$work/single" "$work/farm"
echo "farm run with one server killed: outputs identical to the single-server run"
# The killed server held streams: they broke and were reopened elsewhere.
grep -q "reopened" "$work/farm.txt" || { echo "no stream broke: the killed server had no work"; exit 1; }

# Every frame exactly once, in order: sequence of sensor rows is complete.
rows=$(tail -n +2 "$work/farm/sensors/sidescan.csv" | wc -l)
ref_rows=$(tail -n +2 "$work/single/sensors/sidescan.csv" | wc -l)
[ "$rows" -eq "$ref_rows" ] || { echo "side-scan rows $rows != $ref_rows"; exit 1; }

# The restarted server takes work again.
start_server b
servers="127.0.0.1:$port_a,127.0.0.1:$port_b,127.0.0.1:$port_c"
"$dynamics_client" run --scenario "$source_dir/dynamics_client/scenarios/uris_survey.yaml" \
  --server "$servers" --out "$work/again" >/dev/null
mport=$(grep -o 'metrics on http://[0-9.]*:[0-9]*' "$work/b.log" | tail -1 | sed 's/.*://')
metrics=$(exec 3<>/dev/tcp/127.0.0.1/"$mport"; printf 'GET /metrics HTTP/1.0\r\nHost: x\r\n\r\n' >&3; cat <&3)
served=$(printf '%s\n' "$metrics" | awk '/^bathyray_requests_total\{/ && /code="OK"/ {s += $2} END {print s + 0}')
echo "restarted server b answered $served requests"
[ "$served" -gt 0 ] || { echo "restarted server took no work"; exit 1; }
