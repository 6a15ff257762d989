#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan; build dir build-fuzz) and runs each for
# SECONDS (default 60) over a scratch copy of its seed corpus plus the kept regressions, so the
# committed corpus never grows. Fails if any target finds a crash, leak, timeout or sanitizer
# report; the reproducer is left in build-fuzz/artifacts/<target>/. See docs/robustness.md.
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${TANGLE_FUZZ_BUILD:-build-fuzz}
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTANGLE_WERROR=ON \
  -DTANGLE_FUZZ=ON -DTANGLE_SANITIZE=address,undefined -DBUILD_TESTING=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fuzzers

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0

failed=()
for target in fuzz_scenario fuzz_roadmap fuzz_plan fuzz_pose; do
  work="$build/fuzz-run/$target"
  artifacts="$build/artifacts/$target"
  rm -rf "$work" "$artifacts"
  mkdir -p "$work" "$artifacts"
  cp fuzz/corpus/"$target"/* "$work"/
  cp fuzz/regressions/"$target"/* "$work"/ 2>/dev/null || true
  dict=()
  [ -f "fuzz/dict/$target.dict" ] && dict=(-dict="fuzz/dict/$target.dict")
  echo "== $target: ${seconds}s"
  if "$build/bin/$target" "$work" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
       >"$build/$target.log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$build/$target.log" | tail -2 || true
  else
    echo "!! $target FAILED (log: $build/$target.log, reproducer: $artifacts/)"
    grep -B2 -A30 -E 'ERROR: |==ERROR|runtime error|unexpected|deadly signal' "$build/$target.log" | head -60 || true
    failed+=("$target")
  fi
done
echo "fuzz: $((4 - ${#failed[@]})) passed, ${#failed[@]} failed"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed targets: ${failed[*]}"
  exit 1
fi
