#!/usr/bin/env bash
# sanitize_all.sh [address|thread] — the whole sanitizer suite, beyond the subset CI runs.
#
#   address  (default) every target with clang's AddressSanitizer + UndefinedBehaviorSanitizer
#            in build-asan/, then every ctest test there (the server and its clients included:
#            the daemon tests drive the sanitized graspd binary). About 15 min to build and
#            30 min to test on 2 cores.
#   thread   ThreadSanitizer in build-tsan/: the server and its clients, then the server, job
#            and learning tests (daemon_tests, the grid search, the parallel DCH tests).
#
# CI runs the part that fits its time: the fuzzers, core_tests and proto_tests under
# ASan+UBSan (tests/fuzz/CMakeLists.txt). Suppressions: tests/fuzz/lsan.supp (assimp's own
# leaks) and tests/fuzz/tsan.supp (by name; see there).
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:-address}
here=$PWD/tests/fuzz
case "$mode" in
  address) dir=build-asan sanitize=address,undefined ;;
  thread) dir=build-tsan sanitize=thread ;;
  *) echo "usage: $0 [address|thread]" >&2; exit 2 ;;
esac
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DGRASPD_SANITIZE="$sanitize" -DGRASPD_BUILD_BENCHMARKS=OFF \
  >/dev/null
# The tests' own waiting limits (wait_for_job, the Python client's) stretch by this factor:
# the sanitized server is several times slower.
export GRASPD_TEST_TIME_SCALE=${GRASPD_TEST_TIME_SCALE:-10}
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$here/lsan.supp
export TSAN_OPTIONS="suppressions=$here/tsan.supp halt_on_error=1 second_deadlock_stack=1"
# LLVM's OpenMP runtime is not built with TSan; its Archer tool (libomp-14-dev) tells TSan the
# happens-before of OpenMP's barriers and forks, without which every loop would be a "race".
if [ "$mode" = thread ]; then
  archer=$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | sort -V | tail -1)
  [ -n "$archer" ] || { echo "sanitize_all.sh: no libarcher.so (apt-get install libomp-dev)" >&2; exit 1; }
  export OMP_TOOL_LIBRARIES=$archer
fi
if [ "$mode" = address ]; then
  cmake --build "$dir" --parallel "$(nproc)"
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" --timeout 1800
else
  cmake --build "$dir" --parallel "$(nproc)" --target graspd graspctl graspd-load daemon_tests \
    core_tests
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" --timeout 1800 \
    -R '^(Methods|Hostile|HostileFiles|Reports|Resume|Connections|Storage|ExperimentJob|ProtocolDoc|Load|OutputFiles|Config|GridSearch|DchDeterminism)\.'
fi
