#!/usr/bin/env bash
# End to end: the control port in lock-step mode. dynamics_client flies
# tests/e2e/control_port_remus.yaml (REMUS 100, no mission) with --control-port 0
# --control-mode lock-step; example_controller, another process, holds 5 m depth and
# flies three waypoints from the port's sensor readings. Checked on the true
# trajectory.csv: after the dive (t > 40 s) the depth stays within 0.5 m of 5 m, and the
# vehicle passes within 8 m of every waypoint, in order. A second identical run must
# give an identical trajectory.csv (lock-step is deterministic).
set -euo pipefail
dynamics_client=$1
example_controller=$2
source_dir=$3
work=$(mktemp -d)
client_pid=""
cleanup() {
  if [ -n "$client_pid" ]; then kill "$client_pid" 2>/dev/null || true; wait "$client_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

scenario="$source_dir/tests/e2e/control_port_remus.yaml"
waypoints="110,40;110,140;40,140"

fly() {  # fly OUT_DIR
  local out=$1
  "$dynamics_client" run --scenario "$scenario" --control-port 0 --control-mode lock-step \
    --control-port-file "$work/port.$out" --out "$work/$out" >"$work/$out.client.log" 2>&1 &
  client_pid=$!
  for _ in $(seq 1 400); do [ -s "$work/port.$out" ] && break; sleep 0.05; done
  [ -s "$work/port.$out" ] || { echo "dynamics_client did not open its control port"; cat "$work/$out.client.log"; exit 1; }
  "$example_controller" --target "127.0.0.1:$(cat "$work/port.$out")" --waypoints "$waypoints" \
    --start 30,40 --depth 5 --rpm 1200 --accept 5 --advance 10 \
    >"$work/$out.controller.json" 2>"$work/$out.controller.log" \
    || { echo "example_controller failed"; cat "$work/$out.controller.log"; exit 1; }
  wait "$client_pid" || { echo "dynamics_client failed"; cat "$work/$out.client.log"; exit 1; }
  client_pid=""
  echo "controller: $(cat "$work/$out.controller.json")"
}

fly a
python3 - "$work/a/trajectory.csv" "$waypoints" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
waypoints = [tuple(map(float, w.split(","))) for w in sys.argv[2].split(";")]
held = [float(r["z_m"]) for r in rows if float(r["t_s"]) > 40.0]
worst = max(abs(z - 5.0) for z in held)
print(f"depth after 40 s: {min(held):.2f} .. {max(held):.2f} m (worst error {worst:.2f} m)")
assert worst < 0.5, f"depth not held within 0.5 m of 5 m: worst error {worst:.3f} m"
def dist(i, w):
    return math.hypot(float(rows[i]["x_m"]) - w[0], float(rows[i]["y_m"]) - w[1])
i = 0
for w in waypoints:
    # In order: the first pass within 8 m, followed to its closest approach.
    while i < len(rows) and dist(i, w) >= 8.0:
        i += 1
    assert i < len(rows), f"waypoint {w} not reached within 8 m (in order)"
    while i + 1 < len(rows) and dist(i + 1, w) < dist(i, w):
        i += 1
    print(f"waypoint {w}: closest approach {dist(i, w):.2f} m at t = {float(rows[i]['t_s']):.1f} s")
PY
grep -q ",connected," "$work/a/control_events.csv"
grep -q ",end," "$work/a/control_events.csv"
if grep -q ",failsafe," "$work/a/control_events.csv"; then
  echo "unexpected failsafe:"; cat "$work/a/control_events.csv"; exit 1
fi

fly b
cmp "$work/a/trajectory.csv" "$work/b/trajectory.csv"
cmp "$work/a/sensors/depth.csv" "$work/b/sensors/depth.csv"
echo "lock-step: two runs give identical trajectory.csv ($(wc -l <"$work/a/trajectory.csv") lines)"
