#!/usr/bin/env bash
# Installs every build and run dependency of Bathyray from Debian 12's apt repositories.
# Nothing is fetched from anywhere else. Safe to run repeatedly.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache git
  libembree-dev                       # Embree 3.13: acoustic ray tracing
  libosmesa6-dev                      # OSMesa (llvmpipe): camera rasterisation
  libopencv-dev                       # image encoding, PNG heightmaps
  libeigen3-dev                       # dynamics, frames
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto
  libcgal-dev libgmp-dev libmpfr-dev  # meshes, Delaunay triangulation, readers
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev                     # scenario/vehicle YAML
  nlohmann-json3-dev                  # JSON output
  libtbb-dev                          # worker parallelism
  libcli11-dev                        # command lines
  libssl-dev                          # SHA-256 scene content hashes
  gnuplot-nox                         # benchmark report plots (scripts/bench.sh)
  prometheus-cpp-dev                  # render_server --metrics-port (Prometheus text format)
  clang libclang-rt-14-dev            # libFuzzer targets (tests/fuzz, scripts/fuzz.sh)
  libcoin-dev                         # VRML97 worlds of NEPTUNE (dynamics_client import)
  libassimp-dev                       # MilkShape .ms3d and other meshes of SubSim
  libpugixml-dev                      # SubSim XML files
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
