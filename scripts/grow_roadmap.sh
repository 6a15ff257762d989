#!/usr/bin/env bash
# Regrows the paper's mode of the ring roadmap (scenarios/roadmaps/ring_card_paper.yaml) with the
# human-in-the-loop tools, as it was grown: 50 typed poses and 3 GrowRoadmap pairs (Algorithm 1).
# The shipped default, scenarios/roadmaps/ring_card.yaml, is built from the geometry alone:
#   tangle roadmap auto models/puzzle/ring_card.xml --out scenarios/roadmaps/ring_card.yaml --seed 1
# Poses are in the card frame (x width, y up, z normal); rotation "ROT" composes rotations about
# the card axes left to right, in degrees (docs/ring-planner.md). The grow steps are time-limited,
# so a regrown file can differ from the committed one in its free-space samples.
# Usage: scripts/grow_roadmap.sh [TANGLE_BINARY] [OUT.yaml]
set -euo pipefail
cd "$(dirname "$0")/.."
tangle=${1:-build/bin/tangle}
out=${2:-scenarios/roadmaps/ring_card_paper.yaml}
rm -f "$out"
"$tangle" roadmap init "$out"
add() { "$tangle" roadmap add "$out" "$1"; }
grow() { "$tangle" roadmap grow "$out" --start "$1" --goal "$2" --seed 1 --time 20; }

# Hooked around a hole's top rim: ring plane = card y-z plane, centre 8 cm above the lower
# crossing. Base orientation y90z180 puts the ring axis on card x and the gap on card +z;
# a leading xS spins the ring about its own axis (S = 90 brings the gap to the lower crossing).
# A leading y180 flips the ring about the vertical (the opposite linking sign).
for hole in -0.08 0.08; do
  for flip in "" "y180"; do
    add "$hole,0.08,0:${flip}x0y90z180"      # hooked, gap away from the card
    add "$hole,0.08,0:${flip}x90y90z180"     # spun: gap at the crossing inside the hole
    add "$hole,0.155,0:${flip}x90y90z180"    # slid up: the rim passed through the gap; free
    add "$hole,0.26,0:${flip}x90y90z180"     # lifted clear above the card
  done
done

# Through both holes around the bridge (CenterHook): ring plane = card x-z plane, centre at the
# card origin; BASE x90 puts the ring axis on card -y (x-90: on +y, the flipped sign). A
# trailing z90 turns the gap toward card +-z; without it the gap sits at the crossing in hole_b.
# Then the ring turns about the card normal through hole_a's centre by PHI: the crossing in
# hole_b rises through the rim above hole_b inside the gap (the narrow passage), and at PHI = 90
# the ring is hooked around hole_a alone. Small steps keep the straight SE(3) edges within a
# fraction of a millimetre of that screw motion.
centre_chain() {  # $1 = x90 or x-90
  local base=$1
  add "0,0,0:${base}z90"
  add "0,0,0:${base}"
  for phi in 3 6 9 12 15 18 21 24 27 30 40 50 60 75 90; do
    local pos
    pos=$(awk -v p="$phi" 'BEGIN { r = p * atan2(0, -1) / 180;
      printf "%.6f,%.6f,0", -0.08 + 0.08 * cos(r), 0.08 * sin(r) }')
    add "$pos:z${phi}${base}"
  done
}
centre_chain x90
centre_chain x-90

# Free space around the card, grown by Algorithm 1: each pair is added only if it is not yet
# linked to one component, then sampling connects it.
grow "-0.08,0.26,0:x90y90z180" "-0.08,0.02,-0.22:x-90"   # above hole_a -> flat in front (robot side)
grow "0.08,0.26,0:x90y90z180" "0.08,0.02,0.22:x-90"      # above hole_b -> flat behind the card
grow "-0.25,0.0,-0.15:y90" "0.25,0.0,0.15:y90"           # beside the card, left -> right, around it
"$tangle" roadmap info "$out" --verify
