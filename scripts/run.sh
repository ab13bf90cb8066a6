#!/usr/bin/env bash
# The main job: installs what is needed, builds, and runs the benchmark of the paper's 25 % city.
# Arguments replace the default config (data/city25.cfg).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
if [ $# -eq 0 ]; then set -- data/city25.cfg; fi
if [ -x build/apps/planbench/planbench ]; then
  exec build/apps/planbench/planbench "$@"
fi
exec build/apps/skyplan/skyplan map --config "$@"
