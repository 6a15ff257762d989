#!/usr/bin/env bash
# Configures and builds tangle in Release (build dir: $TANGLE_BUILD or ./build).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TANGLE_BUILD:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTANGLE_WERROR=ON >/dev/null
cmake --build "$build" -j"$(nproc)"
