#!/usr/bin/env bash
# The main job: installs what is needed, builds, and runs the benchmark of the paper's 25 % city
# (planbench data/city25.cfg, writing out/city25/city25.log and city25.scene.json).
# Arguments replace the default (data/city25.cfg --output out/city25) and go to planbench.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
if [ $# -eq 0 ]; then set -- data/city25.cfg --output out/city25; fi
mkdir -p out/city25
exec "${SKYPLAN_BUILD_DIR:-build}/apps/planbench/planbench" "$@"
