#!/usr/bin/env bash
# Set-up command (1): install the Debian packages, build, and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" -eq 0 ] && bash scripts/install-deps.sh
bash scripts/build.sh
build=${TANGLE_BUILD:-build}
mkdir -p out
"$build/bin/tangle" check models/scene.xml
"$build/bin/tangle" check models/puzzle/ring_card.xml
"$build/bin/tangle" snapshot models/scene.xml out/scene.png --key home --camera overview --size 1280x720
