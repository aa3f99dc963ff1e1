#!/usr/bin/env bash
# Resident memory of dynamics_client flying the URIS survey with four sensors
# (echo-sounder, side-scan, multibeam, DVL) against a render_server on loopback, as a
# client on a vehicle's computer would with the renderer elsewhere. Prints the peak RSS
# of the client, of a trivial client run (one second, no sensors: the cost of the
# binary and its shared libraries), and of the server.
# Usage: bench/client_memory.sh [BUILD_DIR]   (default: build)
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$source_dir/build}
work=$(mktemp -d)
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then pkill -P "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

/usr/bin/time -f "%M" -o "$work/server_rss" "$build/render_server/render_server" \
  --listen 127.0.0.1:0 --port-file "$work/port" >"$work/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 200); do [ -s "$work/port" ] && break; sleep 0.05; done
port=$(cat "$work/port")

sed "s|\.\./vehicles/uris.yaml|$source_dir/dynamics_client/vehicles/uris.yaml|; s|\.\./\.\./terrains/|$source_dir/terrains/|" \
  "$source_dir/dynamics_client/scenarios/uris_survey.yaml" >"$work/survey4.yaml"
cat >>"$work/survey4.yaml" <<'YAML'
  - name: dvl
    rate_hz: 5
    dvl: {beam_angle_rad: 0.5236, beam_half_angle_rad: 0.02, max_altitude_m: 80, water_track: true}
YAML
/usr/bin/time -f "%M" -o "$work/client_rss" "$build/dynamics_client/dynamics_client" run \
  --scenario "$work/survey4.yaml" --server "127.0.0.1:$port" --out "$work/out" >"$work/client.log"
/usr/bin/time -f "%M" -o "$work/trivial_rss" "$build/dynamics_client/dynamics_client" run \
  --vehicle "$source_dir/dynamics_client/vehicles/uris.yaml" --duration 1 --thrust motor0=100 \
  --server "127.0.0.1:$port" --out "$work/trivial" >/dev/null
# GNU time ignores SIGINT while it waits: signal the server under it.
pkill -INT -P "$server_pid" || true; wait "$server_pid" 2>/dev/null || true; server_pid=""
frames=$(grep -E "^  frames" "$work/client.log" | sed 's/^ *//')
echo "client survey, 4 sensors, remote server: $(( $(cat "$work/client_rss") / 1024 )) MiB peak RSS ($frames)"
echo "client trivial run (binary + shared libraries): $(( $(cat "$work/trivial_rss") / 1024 )) MiB peak RSS"
echo "render_server: $(( $(cat "$work/server_rss") / 1024 )) MiB peak RSS"
