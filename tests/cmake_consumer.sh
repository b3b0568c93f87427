#!/usr/bin/env bash
# cmake_consumer.sh BUILD_DIR SOURCE_DIR — another project uses graspd as a CMake package:
# `cmake --install` into a temporary prefix, then tests/consumer (find_package(graspd),
# graspd::core and graspd::learning) is configured against that prefix alone, built and run.
# Its includes must come from the prefix, and the baselines from the installed PCL module.
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "cmake_consumer: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" >/dev/null
for f in include/graspd/core/features/dch.h include/graspd/core/geometry/point_cloud.h \
  lib/libgraspd_core.a lib/libgraspd_learning.a lib/cmake/graspd/graspdConfig.cmake; do
  [ -e "$work/prefix/$f" ] || fail "not installed: $f"
done
[ -e "$work/prefix/include/graspd/core/io/cloud_formats.h" ] && fail "a private header is installed"

cmake -S "$source/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log" 2>&1 \
  || { cat "$work/configure.log" >&2; fail "find_package(graspd) failed"; }
cmake --build "$work/consumer" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "build failed"; }
# The compile line names the installed headers, never the source tree's.
grep -q -- "-isystem $work/prefix/include/graspd" "$work/consumer/compile_commands.json" 2>/dev/null \
  || grep -rq "$work/prefix/include/graspd" "$work/consumer/build.ninja" \
  || fail "the consumer does not include from the prefix"
grep -rq "$source/core" "$work/consumer/build.ninja" && fail "the consumer includes the source tree"

out=$(cd "$work" && GRASPD_PCL_MODULE="$work/prefix/lib/graspd/libgraspd_pcl.so" \
  "$work/consumer/consumer")
echo "$out"
grep -q "^normals: 2000$" <<<"$out" || fail "no normals"
grep -Eq "^dch: 72 x 2000, [0-9]+ ok$" <<<"$out" || fail "no DCH"
grep -q "^shot: 352 values$" <<<"$out" || fail "no SHOT through the installed module"
grep -Eq "^svm: training AUC [01]\.[0-9]{2}$" <<<"$out" || fail "no SVM"
echo "cmake_consumer: find_package(graspd) from ${work}/prefix builds and runs"
