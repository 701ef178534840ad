#!/usr/bin/env bash
# Install the Debian 12 packages shoal needs, only those missing. Idempotent: a machine that has
# them all is left alone (no apt-get update, no network).
set -euo pipefail
pkgs=(
  cmake make gcc libc6-dev pkgconf   # toolchain
  libyaml-dev                        # every input file (YAML)
  libjansson-dev                     # --json output
  libgsl-dev                         # adaptive quadrature for module integrals
  liblapacke-dev liblapack-dev libblas-dev libslicot-dev  # linearisation, Riccati (LQR)
  gnuplot-nox                        # PNG plots (pngcairo)
  liboctomap-dev g++                 # world/: the seabed OctoMap and its C++ shim
  octomap-tools                      # optional: OctoMap's own tools read our .bt in tests
  cyclonedds-dev cyclonedds-tools    # fleet/dds/: state, commands, events over DDS (idlc)
  clang libclang-rt-14-dev libomp-dev  # tests/fuzz/: libFuzzer targets (scripts/fuzz.sh)
)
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
