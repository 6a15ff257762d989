#!/usr/bin/env bash
# Set-up command (2): install the Debian packages, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" -eq 0 ] && bash scripts/install-deps.sh
bash scripts/build.sh
build=${TANGLE_BUILD:-build}
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600
