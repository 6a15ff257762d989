# CenterHook (paper section IV): the ring passes through both holes around the bridge; it must
# come out, flip, and go back through both holes with both linking signs reversed.
# Poses in the card frame (docs/scenario-format.md).
name: centerhook
problem: CenterHook
description: Through both holes around the bridge; take it out, flip it, put it back.
scene_model: ../models/scene.xml
object_model: ../models/puzzle/ring_card.xml
roadmap: roadmaps/ring_card.yaml
card_pose: [0.65, 0.0, 0.95, 0.5, 0.5, 0.5, 0.5]
ring:
  start: "0,0,0:x90z70"     # in the card's x-z plane through both hole centres, gap in front
  goal: "0,0,0:x-90z110"    # the same circle, ring axis reversed (both signs flip)
  start_support: fixture
  goal_support: fixture
planning:
  resolution: 0.001
  time_limit: 30
