#!/usr/bin/env bash
# End to end, the dataset tool through its CLI on the tiny config:
#  1. embedded render service -> reference dataset;
#  2. two loopback render_servers (--server a,b) -> byte-identical to the reference;
#  3. a run stopped with SIGINT (Ctrl-C) once a sample is complete exits 130 with no
#     dataset-wide files, and the same command again resumes (skipping finished
#     samples) to a dataset byte-identical to the reference.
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
config="$source_dir/dynamics_client/datasets/tiny.yaml"

start_server() {  # name -> sets port_<name>
  local name=$1
  "$render_server" --listen 127.0.0.1:0 --port-file "$work/$name.port" --threads 1 \
    >"$work/$name.log" 2>&1 &
  pids+=("$!")
  for _ in $(seq 1 200); do [ -s "$work/$name.port" ] && break; sleep 0.05; done
  [ -s "$work/$name.port" ] || { echo "render_server $name did not start"; cat "$work/$name.log"; exit 1; }
  eval "port_$name=$(cat "$work/$name.port")"
}

"$dynamics_client" dataset --config "$config" --out "$work/embedded" >"$work/embedded.txt" 2>&1 \
  || { cat "$work/embedded.txt"; exit 1; }
cat "$work/embedded.txt"

start_server a
start_server b
"$dynamics_client" dataset --config "$config" --out "$work/farm" \
  --server "127.0.0.1:$port_a,127.0.0.1:$port_b" >"$work/farm.txt" 2>&1 \
  || { cat "$work/farm.txt"; exit 1; }
diff -r "$work/embedded" "$work/farm"
echo "two-server dataset identical to the embedded one"

# Interrupt once the first sample is complete (--concurrent 1: samples one at a time).
"$dynamics_client" dataset --config "$config" --out "$work/resumed" --concurrent 1 \
  >"$work/first.txt" 2>&1 &
client=$!
for _ in $(seq 1 2000); do
  [ -e "$work/resumed/samples/000000/sample.json" ] && break
  sleep 0.005
done
kill -INT "$client"
status=0
wait "$client" || status=$?
cat "$work/first.txt"
if [ "$status" -eq 0 ]; then
  # The last sample may have finished before the signal arrived: then nothing is left.
  echo "run finished before SIGINT took effect; interrupt test inconclusive"; exit 1
fi
[ "$status" -eq 130 ] || { echo "interrupted run exited $status, expected 130"; exit 1; }
[ ! -e "$work/resumed/summary.json" ] || { echo "interrupted run wrote summary.json"; exit 1; }
"$dynamics_client" dataset --config "$config" --out "$work/resumed" --concurrent 1 >"$work/second.txt" 2>&1 \
  || { cat "$work/second.txt"; exit 1; }
cat "$work/second.txt"
grep -q "resumed)" "$work/second.txt"
grep -Eq "\(([1-9][0-9]*) resumed\)" "$work/second.txt" || { echo "nothing was resumed"; exit 1; }
diff -r "$work/embedded" "$work/resumed"
echo "interrupted and resumed dataset identical to the uninterrupted one"
