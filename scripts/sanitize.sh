#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DSKYPLAN_SANITIZE=ON) in build-asan (or $SKYPLAN_ASAN_DIR) and runs the whole ctest suite
# under it. Compiler: $CXX if set, else the default c++ (gcc on Debian; clang works as well).
# Any sanitizer report fails the test that triggered it (halt_on_error, -fno-sanitize-recover).
# The Python module is left out (an ASan library cannot load into an uninstrumented python3).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SKYPLAN_ASAN_DIR:-build-asan}
jobs=${SKYPLAN_JOBS:-$(nproc)}
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKYPLAN_SANITIZE=ON \
  -DSKYPLAN_WERROR=ON -DSKYPLAN_BUILD_PYTHON=OFF "$@" >/dev/null
cmake --build "$build" -j"$jobs"
built=$(date +%s)
# detect_leaks: the tests must not leak either; OMPL/OctoMap singletons are reachable, not leaks.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
(cd "$build" && ctest --output-on-failure -j"$jobs" --timeout 1800)
echo "sanitize.sh: build $((built - start)) s, tests $(($(date +%s) - built)) s"
