#!/usr/bin/env bash
# cmake --install into a fresh prefix: the installed package imports from
# PREFIX/lib/python3/dist-packages, finds the installed programs in PREFIX/bin, and
# renders with a local render_server; the installed dynamics_client renders embedded
# (its module in PREFIX/lib/bathyray).
set -euo pipefail
build="$(cd "$1" && pwd)"; source_dir="$(cd "$2" && pwd)"; python="$3"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
cd "$prefix"
PYTHONPATH="$prefix/lib/python3/dist-packages" "$python" - "$prefix" "$source_dir" <<'PY'
import os, sys
prefix, source = sys.argv[1], sys.argv[2]
import bathyray
from bathyray.programs import find_program
assert bathyray.__file__.startswith(prefix), bathyray.__file__
for name in ("render_server", "dynamics_client"):
    assert find_program(name) == os.path.join(prefix, "bin", name), find_program(name)
with bathyray.local_server() as server, bathyray.RenderClient(server.address) as client:
    ping = client.echo_sounder(os.path.join(source, "terrains", "flat_30m.asc"),
                               pose_ned=(10, 10, 5, 0, 0, 0))
assert ping.has_return and abs(ping.range_m - 25.0) < 0.1, ping.range_m
print("installed package OK")
PY
"$prefix/bin/dynamics_client" render --scene "$source_dir/terrains/flat_30m.asc" --sensor echo \
  --pose 10,10,5,0,0,0 --out "$prefix/echo.json" > /dev/null
grep -q '"range_m": 25' "$prefix/echo.json"
echo "installed dynamics_client OK"
