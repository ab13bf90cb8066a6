#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -DSKYPLAN_FUZZ=ON: -fsanitize=fuzzer,address,undefined) in
# build-fuzz (or $SKYPLAN_FUZZ_DIR) and runs each target for a fixed time
# ($SKYPLAN_FUZZ_SECONDS, default 30 s) from a corpus seeded with data/ and test/fuzz/corpus/.
# Fails on the first finding (crash, sanitizer report, timeout > 10 s or RSS > 2 GB); the crashing
# input is left in build-fuzz/findings/<target>/ - copy it to test/fuzz/regressions/<target>/ and
# fix the bug. Usage: scripts/fuzz.sh [target...]   (default: all targets)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${SKYPLAN_FUZZ_DIR:-build-fuzz}
seconds=${SKYPLAN_FUZZ_SECONDS:-30}
jobs=${SKYPLAN_JOBS:-$(nproc)}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(config octomap movingai cityjson geojson planner)
cc=${SKYPLAN_FUZZ_CC:-clang}; cxx=${SKYPLAN_FUZZ_CXX:-clang++}
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (apt-get install clang)" >&2; exit 1; }

start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKYPLAN_FUZZ=ON \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DSKYPLAN_BUILD_APPS=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}")
echo "fuzz.sh: build $(($(date +%s) - start)) s"

# Seeds: the committed corpus, the regressions and the matching files of data/.
seeds() {
  case $1 in
    config) ls "$root"/data/*.cfg ;;
    octomap) ls "$root"/data/*.bt ;;
    movingai) ls "$root"/data/*.3dmap ;;
    cityjson) ls "$root"/data/rotterdam_subset.json "$root"/test/city/data/*.city.json ;;
    geojson) ls "$root"/test/city/data/*.geojson ;;
  esac
}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
  work="$build/corpus/$t"; findings="$build/findings/$t"
  mkdir -p "$work" "$findings"
  cp -n "$root/test/fuzz/corpus/$t"/* "$root/test/fuzz/regressions/$t"/* "$work"/ 2>/dev/null || true
  for f in $(seeds "$t"); do cp -n "$f" "$work"/; done
  dict=()
  [ -f "$root/test/fuzz/$t.dict" ] && dict=(-dict="$root/test/fuzz/$t.dict")
  t0=$(date +%s)
  if "$build/test/fuzz/fuzz_$t" "$work" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -artifact_prefix="$findings/" -print_final_stats=1 \
       >"$build/fuzz_$t.log" 2>&1; then
    echo "fuzz.sh: $t: $(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$t.log" | grep -o '[0-9]*$') runs in $(($(date +%s) - t0)) s, no finding"
  else
    echo "fuzz.sh: $t: FINDING (see $build/fuzz_$t.log, input in $findings/)" >&2
    tail -40 "$build/fuzz_$t.log" >&2
    status=1
  fi
done
echo "fuzz.sh: total $(($(date +%s) - start)) s"
exit $status
