#!/usr/bin/env bash
# End to end: start render_server on a loopback port, fly the demo scenario against it
# and against the embedded render service, and require identical outputs. The same
# for one `render` frame, and the open-loop CLI's trajectory header.
set -euo pipefail
render_server=$1
dynamics_client=$2
source_dir=$3
work=$(mktemp -d)
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$render_server" --listen 127.0.0.1:0 --port-file "$work/port" >"$work/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 200); do [ -s "$work/port" ] && break; sleep 0.05; done
[ -s "$work/port" ] || { echo "render_server did not start"; cat "$work/server.log"; exit 1; }
port=$(cat "$work/port")
scenario="$source_dir/dynamics_client/scenarios/uris_survey.yaml"

"$dynamics_client" run --scenario "$scenario" --server "127.0.0.1:$port" --out "$work/remote"
"$dynamics_client" run --scenario "$scenario" --out "$work/embedded"
diff -r "$work/remote" "$work/embedded"
echo "run: remote and embedded outputs identical ($(wc -l <"$work/remote/trajectory.csv") trajectory lines)"

expected="t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps"
# The foundation's columns lead; actuator states follow.
case "$(head -n1 "$work/remote/trajectory.csv")" in "$expected",*) ;; *) echo "bad trajectory header"; exit 1;; esac
for f in run.json summary.json; do [ -s "$work/remote/$f" ] || { echo "missing $f"; exit 1; }; done
grep -q '"seeds"' "$work/remote/run.json" || { echo "run.json lacks seeds"; exit 1; }
rows=$(tail -n +2 "$work/remote/sensors/downward.csv" | wc -l)
[ "$rows" -eq 301 ] || { echo "expected 301 echo-sounder rows (60 s at 5 Hz), got $rows"; exit 1; }
failed=$(tail -n +2 "$work/remote/sensors/downward.csv" | awk -F, '$3 != 0' | wc -l)
[ "$failed" -eq 0 ] || { echo "$failed echo-sounder frames failed"; exit 1; }

for f in sidescan_waterfall.png multibeam.ply sidescan.csv multibeam.csv sidescan.jsonl multibeam.jsonl; do
  [ -s "$work/remote/sensors/$f" ] || { echo "missing sensors/$f"; exit 1; }
done
head -c 8 "$work/remote/sensors/sidescan_waterfall.png" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "waterfall is not a PNG"; exit 1; }
head -n 1 "$work/remote/sensors/multibeam.ply" | grep -qx "ply" || { echo "multibeam.ply is not a PLY"; exit 1; }

pose="100,100,5,0,0,0"
"$dynamics_client" render --scene "$source_dir/terrains/flat_30m.asc" --sensor echo --pose "$pose" \
  --server "127.0.0.1:$port" --out "$work/remote.json"
"$dynamics_client" render --scene "$source_dir/terrains/flat_30m.asc" --sensor echo --pose "$pose" \
  --out "$work/embedded.json"
cmp "$work/remote.json" "$work/embedded.json"
grep -q '"range_m": 25' "$work/remote.json" || { echo "flat 30 m seabed from 5 m should give range 25"; cat "$work/remote.json"; exit 1; }
for sensor in sss mbes; do
  "$dynamics_client" render --scene "$source_dir/terrains/flat_30m.asc" --sensor $sensor --pose "$pose" \
    --server "127.0.0.1:$port" --out "$work/remote_$sensor.json"
  "$dynamics_client" render --scene "$source_dir/terrains/flat_30m.asc" --sensor $sensor --pose "$pose" \
    --out "$work/embedded_$sensor.json"
  cmp "$work/remote_$sensor.json" "$work/embedded_$sensor.json"
done
grep -q '"sample_spacing_m"' "$work/remote_sss.json" || { echo "sss JSON lacks sample_spacing_m"; exit 1; }
grep -q '"point_ned_m"' "$work/remote_mbes.json" || { echo "mbes JSON lacks point_ned_m"; exit 1; }

"$dynamics_client" run --vehicle "$source_dir/dynamics_client/vehicles/uris.yaml" --duration 3 \
  --thrust motor0=500,motor1=500 --server "127.0.0.1:$port" --out "$work/openloop"
case "$(head -n1 "$work/openloop/trajectory.csv")" in "$expected",*) ;; *) echo "bad open-loop header"; exit 1;; esac

# Bad input on the command line: a clear message and exit code 2, server still up.
if "$dynamics_client" render --scene "$source_dir/terrains/flat_30m.asc" --pose "1,2,3" \
     --server "127.0.0.1:$port" --out "$work/bad.json" 2>"$work/bad.err"; then
  echo "a 3-value pose was accepted"; exit 1
fi
grep -q -- "--pose needs 6 values" "$work/bad.err" || { cat "$work/bad.err"; exit 1; }
kill -0 "$server_pid"
