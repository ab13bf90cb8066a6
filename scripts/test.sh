#!/usr/bin/env bash
# Installs what is needed, builds with -Wall -Wextra as errors, and runs the whole test suite.
# Then the hardening stages: the whole suite under ASan+UBSan (scripts/sanitize.sh),
# every fuzz target for $SKYPLAN_FUZZ_SECONDS (default 30 s, scripts/fuzz.sh) and the
# ThreadSanitizer concurrency test (scripts/tsan.sh). SKYPLAN_QUICK=1 skips these extra stages
# (for developers; CI runs them all).
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { echo "test.sh: $1 took $(($(date +%s) - $2)) s"; }
t=$(date +%s)
scripts/install-deps.sh
scripts/build.sh -DSKYPLAN_WERROR=ON
(cd "${SKYPLAN_BUILD_DIR:-build}" && ctest --output-on-failure -j"$(nproc)" --timeout 600)
stage "build + test suite" "$t"
if [ "${SKYPLAN_QUICK:-0}" = "1" ]; then
  echo "test.sh: SKYPLAN_QUICK=1: sanitizer, fuzz and TSan stages skipped"
  exit 0
fi
t=$(date +%s); scripts/sanitize.sh; stage "ASan+UBSan suite (scripts/sanitize.sh)" "$t"
t=$(date +%s); SKYPLAN_FUZZ_SECONDS=${SKYPLAN_FUZZ_SECONDS:-30} scripts/fuzz.sh; stage "fuzzing (scripts/fuzz.sh)" "$t"
t=$(date +%s); scripts/tsan.sh; stage "ThreadSanitizer (scripts/tsan.sh)" "$t"
