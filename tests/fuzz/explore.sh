#!/usr/bin/env bash
# Exploratory fuzzing: a developer's command, never CI's (tests/TESTING.md). libFuzzer mutates from
# each target's seed corpus looking for new inputs; what it finds depends on the seed, the time and
# the machine, so a finding is turned into a saved input (tests/fuzz/crashes/<target>/) with its
# fix, and CI (.ci/extra_checks.sh) replays the saved inputs only.
#
#   BOXCAST_FUZZ_SECONDS  seconds per target (default 300)
#   BOXCAST_FUZZ_TARGETS  which targets, one after the other (default: mesh_loader pack_manifest
#                         pack_images scene)
#   BOXCAST_FUZZ_SEED     libFuzzer -seed (default 0: a new one each run, printed in the log)
#   BOXCAST_FUZZ_BUILD    build folder (default build-fuzz)
#   BOXCAST_JOBS          build parallelism (default: every core)
#
# It works in a temporary folder (printed) and never writes into the repository: per target,
# corpus/ (the seeds plus what libFuzzer added: pick a few small, interesting ones for
# tests/fuzz/corpus/<target>/), log.txt and any crash-*, timeout-*, oom-*, leak-* reproducer.
# Exits non-zero when a target found something.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${BOXCAST_FUZZ_SECONDS:-300}"
seed="${BOXCAST_FUZZ_SEED:-0}"
build="${BOXCAST_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${BOXCAST_JOBS:-$(nproc)}"
read -r -a targets <<< "${BOXCAST_FUZZ_TARGETS:-mesh_loader pack_manifest pack_images scene}"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan_suppressions.txt:print_suppressions=0"

CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DBOXCAST_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build" --target "${targets[@]/#/fuzz_}" -j "$jobs"
work="$(mktemp -d -t boxcast_explore_XXXXXX)"
echo "explore: working in $work"
found=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t/corpus"
  cp -r "$root/tests/fuzz/corpus/$t/." "$work/$t/corpus/"
  echo "explore: fuzzing $t for $seconds s (seed $seed)"
  # -timeout 10: anything slower is a hang worth a look; -max_len keeps inputs small enough to read.
  (cd "$work/$t" && "$build/tests/fuzz/fuzz_$t" -seed="$seed" -max_total_time="$seconds" -timeout=10 \
     -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 -artifact_prefix="$work/$t/" corpus \
     > "$work/$t/log.txt" 2>&1) || true
  grep -E "^INFO: Seed:|^stat::number_of_executed_units|^stat::peak_rss_mb" "$work/$t/log.txt" || true
  added=$(( $(find "$work/$t/corpus" -type f | wc -l) - $(find "$root/tests/fuzz/corpus/$t" -type f | wc -l) ))
  echo "explore: $t added $added corpus entries"
  shopt -s nullglob
  findings=("$work/$t"/crash-* "$work/$t"/timeout-* "$work/$t"/oom-* "$work/$t"/leak-* "$work/$t"/slow-unit-*)
  shopt -u nullglob
  if [ ${#findings[@]} -gt 0 ]; then
    found=1
    echo "explore: $t FOUND: ${findings[*]}"
    grep -m 3 -E "ERROR|SUMMARY|Assertion|runtime error" "$work/$t/log.txt" || true
  fi
done
if [ "$found" -eq 1 ]; then
  echo "explore: save each reproducer in tests/fuzz/crashes/<target>/ (named after what it shows) with its fix"
fi
exit "$found"
