#!/usr/bin/env bash
# test_install.sh BUILD_DIR SOURCE_DIR [C_FLAGS]
# Install the build tree into a scratch prefix, then build tests/install/embed against it as a
# user's project would (find_package(shoal COMPONENTS ...)), run both example programs on the
# installed data files and compare their output with the same programs built in the tree
# (BUILD_DIR/tests/embed_*_intree): the installed package must give the same numbers.
# Also configures a vehicle-only project with OctoMap and Cyclone DDS made unfindable, which
# proves the vehicle component does not need them.
set -euo pipefail
build=$1 src=$2 cflags=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; echo "0 passed, 1 failed"; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log"; fail "cmake --install"; }
# Only the parts' faces are installed, never an internal header.
internal=$(cd "$tmp/prefix/include/shoal" && find . -name '*internal*.h' -o -name 'octomap_shim.h' -o -name 'shoal_cli.h')
[ -z "$internal" ] || fail "internal headers installed: $internal"

cmake -S "$src/tests/install/embed" -B "$tmp/embed" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_C_FLAGS="$cflags" >"$tmp/cfg.log" 2>&1 || { cat "$tmp/cfg.log"; fail "configure embed"; }
cmake --build "$tmp/embed" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "build embed"; }

cmake -S "$src/tests/install/embed" -B "$tmp/embed_vehicle_only" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DEMBED_FLEET=OFF -DCMAKE_DISABLE_FIND_PACKAGE_octomap=ON -DCMAKE_DISABLE_FIND_PACKAGE_CycloneDDS=ON \
  -DCMAKE_C_FLAGS="$cflags" >"$tmp/cfg2.log" 2>&1 ||
  { cat "$tmp/cfg2.log"; fail "vehicle-only configure needed OctoMap or Cyclone DDS"; }
cmake --build "$tmp/embed_vehicle_only" >"$tmp/build2.log" 2>&1 || { cat "$tmp/build2.log"; fail "build vehicle-only"; }

data=$tmp/prefix/share/shoal
"$tmp/embed/embed_vehicle" "$data/vehicle/starfish_ctd.yaml" 1000 >"$tmp/v_installed.txt"
"$build/tests/embed_vehicle_intree" "$src/vehicle/starfish_ctd.yaml" 1000 >"$tmp/v_tree.txt"
"$tmp/embed/embed_fleet" "$data/vehicle/starfish_ctd.yaml" 16 >"$tmp/f_installed.txt"
"$build/tests/embed_fleet_intree" "$src/vehicle/starfish_ctd.yaml" 16 >"$tmp/f_tree.txt"
cat "$tmp/v_installed.txt" "$tmp/f_installed.txt"
diff "$tmp/v_installed.txt" "$tmp/v_tree.txt" || fail "installed embed_vehicle differs from the tree's"
diff "$tmp/f_installed.txt" "$tmp/f_tree.txt" || fail "installed embed_fleet differs from the tree's"
grep -q 'u = ' "$tmp/v_installed.txt" || fail "embed_vehicle printed no speed"
grep -q 'fleet hash' "$tmp/f_installed.txt" || fail "embed_fleet printed no hash"
echo "4 passed, 0 failed"
