# ChangeHole (paper section IV): from the rim above hole_a to the rim above hole_b.
# Poses in the card frame (docs/scenario-format.md).
name: changehole
problem: ChangeHole
description: Move the ring from the rim above hole_a to the rim above hole_b.
scene_model: ../models/scene.xml
object_model: ../models/puzzle/ring_card.xml
roadmap: roadmaps/ring_card.yaml
card_pose: [0.65, 0.0, 0.95, 0.5, 0.5, 0.5, 0.5]
ring:
  start: "-0.08,0.08,0:x20y90z180"   # hooked around hole_a
  goal: "0.08,0.08,0:x-20y90z180"    # hooked around hole_b
  start_support: fixture
  goal_support: fixture
planning:
  resolution: 0.001
  time_limit: 30
