#!/usr/bin/env bash
# Installs every build and run dependency of Bathyray from Debian 12's apt repositories.
# Nothing is fetched from anywhere else. Safe to run repeatedly.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache git
  libembree-dev                       # Embree 3.13: acoustic ray tracing
  libosmesa6-dev                      # OSMesa (llvmpipe): camera rasterisation
  libopencv-dev                       # image encoding, PNG heightmaps
  libpng-dev libjpeg62-turbo-dev      # the client's PNG and JPEG files, without OpenCV
  libeigen3-dev                       # dynamics, frames
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto
  libcgal-dev libgmp-dev libmpfr-dev  # meshes, Delaunay triangulation, readers
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev                     # scenario/vehicle YAML
  nlohmann-json3-dev                  # JSON output
  libtbb-dev                          # worker parallelism
  libcli11-dev                        # command lines
  libssl-dev                          # SHA-256 scene content hashes; TLS of /metrics and the console
  zlib1g-dev                          # tests/hostile writes its PNG bombs with zlib
  gnuplot-nox                         # benchmark report plots (scripts/bench.sh)
  prometheus-cpp-dev                  # render_server --metrics-port (Prometheus text format)
  clang libclang-rt-14-dev            # libFuzzer targets (tests/fuzz, scripts/fuzz.sh)
  libcoin-dev                         # VRML97 worlds of NEPTUNE (dynamics_client import)
  libassimp-dev                       # MilkShape .ms3d and other meshes of SubSim
  libpugixml-dev                      # SubSim XML files
  libcivetweb-dev                     # HTTP + WebSocket: browser console (run --ui-port), /metrics
  chromium curl                       # browser console tests (headless, tests/ui)
  time python3                        # benchmarks (/usr/bin/time -v), layering test
  python3-grpcio python3-protobuf python3-numpy  # the Python package (python/bathyray)
  python3-pytest python3-pil python3-matplotlib  # its tests (PIL reads PNGs) and examples
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# Node.js and npm: only for the tests and for rebuilding the console page from its
# sources (the built page ships in dynamics_client/ui/www; no build needs them). The
# machine's own, else Debian's.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The console's front-end packages, exactly as locked (from the npm registry; nothing
# else is fetched), for the tests: playwright-core drives Debian's chromium (it
# downloads no browser), and esbuild with OpenLayers, uPlot and Bootstrap rebuilds the
# page to check that the shipped one is its build (tests/ui/bundle_fresh.sh, or
# cmake -DBATHYRAY_CONSOLE=ON).
web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/dynamics_client/ui/web"
if [ ! -f "$web/node_modules/.package-lock.json" ] || [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in $web"
  # --ignore-scripts: no package runs code at install (esbuild finds its binary in
  # @esbuild/linux-x64 without its postinstall).
  (cd "$web" && npm ci --ignore-scripts --no-audit --no-fund)
else
  echo "install-deps: console packages already installed"
fi
