#!/usr/bin/env bash
# ThreadSanitizer build of the library and of the concurrency test only (test/concurrency) in
# build-tsan (or $SKYPLAN_TSAN_DIR), then runs it: threads sharing one UrbanMap, each with its
# own GridSearch, plus a shared OctoMapValidityChecker / FclMotionValidator and OMPL planners
# solving concurrently. Any data race report fails the run (halt_on_error).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SKYPLAN_TSAN_DIR:-build-tsan}
jobs=${SKYPLAN_JOBS:-$(nproc)}
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKYPLAN_BUILD_APPS=OFF \
  -DSKYPLAN_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  >/dev/null
cmake --build "$build" -j"$jobs" --target test_concurrency
built=$(date +%s)
# No suppressions: the run is clean without any (OMPL, FCL, OctoMap are not instrumented, so
# races inside them would go unseen; skyplan's own code is all instrumented).
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
SKYPLAN_DATA_DIR=$PWD/data "$build/test/concurrency/test_concurrency"
echo "tsan.sh: build $((built - start)) s, test $(($(date +%s) - built)) s"
