#!/usr/bin/env bash
# Install the Debian 12 packages shoal needs, only those missing. Idempotent: a machine that has
# them all is left alone (no apt-get update, no network).
#   scripts/deps.sh          what building and running shoal needs (scripts/run.sh)
#   scripts/deps.sh --test   and what the test suite needs besides (scripts/test.sh)
set -euo pipefail
pkgs=(
  cmake make gcc libc6-dev pkgconf   # toolchain
  libyaml-dev                        # every input file (YAML)
  libjansson-dev                     # --json output
  libxxhash-dev                      # the checksum that ends every checkpoint (XXH64)
  libgsl-dev                         # adaptive quadrature for module integrals
  liblapacke-dev liblapack-dev libblas-dev libslicot-dev  # linearisation, Riccati (LQR)
  gnuplot-nox                        # PNG plots (pngcairo)
  liboctomap-dev g++                 # world/: the seabed OctoMap and its C++ shim
  cyclonedds-dev cyclonedds-tools    # fleet/dds/: state, commands, events over DDS (idlc)
  libproj-dev                        # world/: local NED <-> WGS-84 (PROJ)
  libgdal-dev                        # world/: geo-referenced bathymetry rasters (GDAL)
  libcivetweb-dev                    # shoal monitor --web: HTTP + WebSocket server
)
test_pkgs=(
  clang libclang-rt-14-dev libomp-dev  # tests/fuzz/: libFuzzer targets (scripts/fuzz.sh)
  octomap-tools                      # OctoMap's own tools read our .bt
  geographiclib-tools                # GeographicLib's CartConvert/GeodSolve/GeoConvert check our geodesy
  chromium python3                   # the live map in a real headless browser (tests/web)
  tmux                               # shoal monitor's terminal view in a pseudo-terminal (tests/cli)
  iproute2 util-linux                # ip, unshare: network tests in a namespace of their own
  libfastrtps-dev fastddsgen         # Fast DDS (ROS 2's default middleware) reads shoal's ROS 2 topics
)
if [ "${1:-}" = "--test" ]; then
  pkgs+=("${test_pkgs[@]}")
fi
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "shoal: installing missing Debian packages: ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
