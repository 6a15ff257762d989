#!/usr/bin/env bash
# Builds tangle with AddressSanitizer + UndefinedBehaviorSanitizer (gcc, -O2 -g; build dir
# build-asan) and runs the unit tests under them. Any sanitizer report fails the run
# (abort_on_error / halt_on_error). See docs/robustness.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TANGLE_ASAN_BUILD:-build-asan}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTANGLE_WERROR=ON \
  -DTANGLE_SANITIZE=address,undefined >/dev/null
cmake --build "$build" -j"$(nproc)"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0

# Excluded: the planning suites that run `tangle solve` / replanning against fixed time limits
# (30 s per solve and per replan). ASan + UBSan slow the planner 2-3x, so these fail on
# "time limit reached", not on any sanitizer report (checked: none in them), and they take
# minutes. Their code paths stay covered sanitized by Solve.*, RingPlanner.*, Disturbance.* and
# the executor tests, and they run unsanitized in scripts/test.sh. The regression and bench
# suites (test_regression, test_bench) carry labels of their own, so -L unit leaves them out.
# Solve.TimeLimitStopsLevelTwo measures the time-limit overshoot, which means nothing at 2-3x
# slower code.
EXCLUDE='^AllProblems/SolveProblem\.|^AllProblems/RingSlip\.|^CardShift\.|^Solve\.TimeLimitStopsLevelTwo$'
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 900 -L unit -E "$EXCLUDE"
