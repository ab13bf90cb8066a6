#!/usr/bin/env bash
# Installs what is needed, builds with -Wall -Wextra as errors, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DSKYPLAN_WERROR=ON
cd "${SKYPLAN_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" --timeout 600
