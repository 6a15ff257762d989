#!/usr/bin/env bash
# Set-up command (1): install the Debian packages, build, and run the main job: check the
# models, a quick benchmark of the four problems (the paper's Table I beside ours), and one
# solution executed in physics and filmed (out/takeout-table/video.mp4: TakeOut on real supports,
# the ring hanging on the card's rim at the start and lying on the table at the end).
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" -eq 0 ] && bash scripts/install-deps.sh
bash scripts/build.sh
bin=${TANGLE_BUILD:-build}/bin
mkdir -p out
"$bin/tangle" check models/scene.xml
"$bin/tangle" roadmap info scenarios/roadmaps/ring_card.yaml --verify
"$bin/tangle" snapshot models/scene.xml out/scene.png --key home --camera overview --size 1280x720
# One solve at a time: a solve uses both cores itself, so two at once would time contention.
"$bin/tangle-bench" --problems all --runs 3 --strategy lazy --jobs 1 --execute --out out/bench
"$bin/tangle" solve scenarios/takeout-table.yaml --seed 1 --out out/takeout-table
"$bin/tangle" render out/takeout-table --size 640x480
echo "table: out/bench/table.md   video: out/takeout-table/video.mp4"
