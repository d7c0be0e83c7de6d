#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and runs
# examples/consumer (copied out of the tree) against that prefix alone, through the CMake
# package and through eaae.pc.
# Usage: install_consumer.sh CMAKE BUILD_DIR CONSUMER_DIR CXX VERSION
set -euo pipefail
cmake_bin=$1 build=$2 consumer=$3 cxx=$4 version=$5
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
prefix="$scratch/prefix"

"$cmake_bin" --install "$build" --prefix "$prefix" > "$scratch/install.log"
for f in include/eaae/dynamics/energy_estimator.hpp lib/libeaae_core.a bin/eaae \
  lib/cmake/eaae/eaaeConfig.cmake lib/pkgconfig/eaae.pc share/doc/eaae/README.md; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f" >&2; exit 1; }
done
# Nothing installed may point back into the source or build tree.
source_dir="$(cd "$consumer/../.." && pwd)"
if grep -rlF -e "$source_dir" -e "$(cd "$build" && pwd)" "$prefix/lib/cmake" "$prefix/lib/pkgconfig"; then
  echo "the installed package refers to the source or build tree" >&2
  exit 1
fi

cp -r "$consumer" "$scratch/consumer"
# Only the prefix: no package registry, no eaae_DIR.
env -u eaae_DIR -u CMAKE_PREFIX_PATH "$cmake_bin" -S "$scratch/consumer" -B "$scratch/build" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF > "$scratch/configure.log" ||
  { cat "$scratch/configure.log"; exit 1; }
grep -q "eaae_DIR:PATH=$prefix/lib/cmake/eaae" "$scratch/build/CMakeCache.txt" ||
  { echo "eaae was not found in $prefix" >&2; grep eaae_DIR "$scratch/build/CMakeCache.txt" >&2; exit 1; }
"$cmake_bin" --build "$scratch/build" -j 2 > "$scratch/build.log" || { cat "$scratch/build.log"; exit 1; }
out="$("$scratch/build/eaae_consumer")"
echo "$out"
grep -q "^eaae $version " <<< "$out"

# The same program through pkg-config.
flags="$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs eaae)"
# shellcheck disable=SC2086
"$cxx" -std=c++20 -O1 "$scratch/consumer/main.cpp" -o "$scratch/eaae_consumer_pc" $flags
"$scratch/eaae_consumer_pc" > /dev/null
echo "pkg-config build runs too"
