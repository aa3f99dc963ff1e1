#!/usr/bin/env bash
# The thin client's figures for the benchmark report (docs/benchmarks.md, "Thin client"):
# its shared libraries (ldd), its peak resident memory flying the URIS survey against a
# loopback render_server (bench/client_memory.sh, /usr/bin/time), and its cold start to
# the first request on the wire (bench/client_cold_start.py, median of RUNS). Prints a
# markdown table; with a second build directory, the same rows for that build too
# (e.g. a build of an older commit), so before/after come from one run.
# Usage: bench/thin_client.sh [BUILD_DIR [OTHER_BUILD_DIR]] [RUNS]
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
builds=()
runs=15
for arg in "$@"; do
  if [[ "$arg" =~ ^[0-9]+$ ]]; then runs=$arg; else builds+=("$(cd "$arg" && pwd)"); fi
done
[ ${#builds[@]} -gt 0 ] || builds=("$source_dir/build")

echo "| build | shared libraries (ldd) | survey, 4 sensors, remote server: peak RSS | trivial run: peak RSS | cold start to first request (median of $runs) |"
echo "|---|---|---|---|---|"
for build in "${builds[@]}"; do
  client="$build/dynamics_client/dynamics_client"
  libs=$(ldd "$client" | wc -l)
  memory=$(bash "$source_dir/bench/client_memory.sh" "$build")
  survey=$(echo "$memory" | sed -n 's/^client survey.*: \([0-9]*\) MiB peak RSS.*/\1/p')
  trivial=$(echo "$memory" | sed -n 's/^client trivial run.*: \([0-9]*\) MiB peak RSS.*/\1/p')
  start=$(python3 "$source_dir/bench/client_cold_start.py" --client "$client" --runs "$runs" |
          sed -n 's/^client cold start to its first request: median \([0-9.]*\) ms (min \([0-9.]*\), max \([0-9.]*\).*/\1 ms (min \2, max \3)/p')
  echo "| \`$build\` | $libs | $survey MiB | $trivial MiB | $start |"
done
