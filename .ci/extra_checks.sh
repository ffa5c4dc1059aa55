#!/usr/bin/env bash
# Extra CI checks (tests/TESTING.md): the unit tests under AddressSanitizer + UndefinedBehavior-
# Sanitizer, the threading tests under ThreadSanitizer, then each libFuzzer target replaying its
# saved inputs (tests/fuzz/corpus/<target>/ and tests/fuzz/crashes/<target>/), each input once. CI fails only when a known input regressed:
# exploring for new inputs depends on the machine (libFuzzer's mutations from a fixed seed differ
# between machines), so it is a developer's command instead (tests/fuzz/explore.sh). Exits non-zero
# on any failure; CI never writes into the repository.
#
#   BOXCAST_FUZZ_TARGETS     which targets (default: mesh_loader asset_import pack_manifest pack_images scene)
#   BOXCAST_JOBS             build parallelism (default: every core)
#   BOXCAST_SKIP_SANITIZERS  1: skip the ASan+UBSan unit tests (while iterating on the fuzz part)
#   BOXCAST_ASAN_BUILD, BOXCAST_FUZZ_BUILD  build folders (default build-asan, build-fuzz)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${BOXCAST_JOBS:-$(nproc)}"
asan_build="${BOXCAST_ASAN_BUILD:-$root/build-asan}"
fuzz_build="${BOXCAST_FUZZ_BUILD:-$root/build-fuzz}"
start=$(date +%s)
# Leaks inside OpenImageIO itself are suppressed (tests/fuzz/lsan_suppressions.txt); ours are not.
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan_suppressions.txt:print_suppressions=0"
stamp() { echo "extra_checks: $1 at $(( $(date +%s) - start )) s"; }

# ---- sanitizers --------------------------------------------------------------------------------
if [ "${BOXCAST_SKIP_SANITIZERS:-0}" != 1 ]; then
  cmake -S "$root" -B "$asan_build" -G Ninja -DBOXCAST_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
  cmake --build "$asan_build" --target boxcast_unit_tests boxcast -j "$jobs"
  stamp "sanitizer build done"
  # Leak checking stays on; halt on the first UBSan report (the build also sets -fno-sanitize-recover).
  # alloc_dealloc_mismatch=0: GCC 12 libstdc++ std::stable_sort frees its nothrow-new temporary buffer
  # in a way ASan reports as new/free (core/pack_manifest.cpp:269 trips it); a toolchain false positive.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:alloc_dealloc_mismatch=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # One gtest shard a core, side by side (the tests already run in parallel under ctest); each
  # shard's log is kept and printed if it fails.
  shard_logs="$(mktemp -d -t boxcast_asan_XXXXXX)"
  pids=()
  for ((i = 0; i < jobs; ++i)); do
    GTEST_TOTAL_SHARDS="$jobs" GTEST_SHARD_INDEX="$i" BOXCAST_VALIDATION=1 \
      "$asan_build/tests/boxcast_unit_tests" --gtest_brief=1 > "$shard_logs/shard-$i.txt" 2>&1 &
    pids+=("$!")
  done
  failed=0
  for ((i = 0; i < jobs; ++i)); do
    if ! wait "${pids[$i]}"; then
      echo "extra_checks: ASan+UBSan unit test shard $((i + 1)) of $jobs FAILED:"
      tail -n 80 "$shard_logs/shard-$i.txt"
      failed=1
    fi
  done
  [ "$failed" -eq 0 ] || exit 1
  grep -h "PASSED\|tests ran" "$shard_logs"/shard-*.txt || true
  rm -rf "$shard_logs"
  stamp "unit tests under ASan+UBSan passed"
else
  stamp "sanitizer checks skipped (BOXCAST_SKIP_SANITIZERS=1)"
fi

# ---- ThreadSanitizer: the worker pool, the cull's barrier and the flock's parallel step -------------
if [ "${BOXCAST_SKIP_SANITIZERS:-0}" != 1 ]; then
  release_build="${BOXCAST_BUILD_DIR:-$root/build}"
  [ -f "$release_build/CMakeCache.txt" ] ||
    cmake -S "$root" -B "$release_build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$release_build" --target boxcast_tsan_tests -j "$jobs"
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1" "$release_build/tests/boxcast_tsan_tests" --gtest_brief=1
  stamp "threading tests under ThreadSanitizer passed"
fi

# ---- fuzz regressions ----------------------------------------------------------------------------
CXX=clang++ cmake -S "$root" -B "$fuzz_build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DBOXCAST_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
read -r -a targets <<< "${BOXCAST_FUZZ_TARGETS:-mesh_loader asset_import pack_manifest pack_images scene}"
cmake --build "$fuzz_build" --target "${targets[@]/#/fuzz_}" -j "$jobs"
stamp "fuzz build done"
work="$(mktemp -d -t boxcast_fuzz_XXXXXX)"
status=0
for t in "${targets[@]}"; do
  # Files, not folders: libFuzzer runs each named file once and writes nothing back (a folder would
  # be a corpus it may add to). Dot files (.gitkeep) are not inputs.
  inputs=()
  for kind in corpus crashes; do
    [ -d "$root/tests/fuzz/$kind/$t" ] || continue
    while IFS= read -r -d '' f; do inputs+=("$f"); done \
      < <(find "$root/tests/fuzz/$kind/$t" -maxdepth 1 -type f ! -name '.*' -print0 | sort -z)
  done
  if [ ${#inputs[@]} -eq 0 ]; then
    echo "extra_checks: fuzz_$t has no saved inputs"; status=1; continue
  fi
  mkdir -p "$work/$t"
  t0=$(date +%s)
  # -timeout as in tests/unit/test_fuzz_regressions.cpp: a hang fails, a slow (loaded) machine does not.
  if (cd "$work/$t" && "$fuzz_build/tests/fuzz/fuzz_$t" -timeout=20 -rss_limit_mb=2048 \
          -artifact_prefix="$work/$t/" "${inputs[@]}" > "$work/$t/log.txt" 2>&1); then
    echo "extra_checks: fuzz_$t replayed ${#inputs[@]} saved inputs in $(( $(date +%s) - t0 )) s: all clean"
  else
    echo "extra_checks: fuzz_$t FAILED on a saved input (the last 'Running:' line below names it); log in $work/$t/"
    tail -n 40 "$work/$t/log.txt"
    status=1
  fi
done
stamp "fuzz regressions done"
if [ "$status" -eq 0 ]; then rm -rf "$work"; fi
exit "$status"
