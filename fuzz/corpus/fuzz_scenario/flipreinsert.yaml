# FlipReinsert (paper section IV): off hole_a, flipped, and hooked back around hole_a with the
# opposite linking sign. Poses in the card frame (docs/scenario-format.md).
name: flipreinsert
problem: FlipReinsert
description: Take the ring off hole_a, flip it over, and hook it back around hole_a.
scene_model: ../models/scene.xml
object_model: ../models/puzzle/ring_card.xml
roadmap: roadmaps/ring_card.yaml
card_pose: [0.65, 0.0, 0.95, 0.5, 0.5, 0.5, 0.5]
ring:
  start: "-0.08,0.08,0:x20y90z180"       # hooked around hole_a
  goal: "-0.08,0.08,0:y180x-20y90z180"   # the same, flipped about the vertical (opposite sign)
  start_support: fixture
  goal_support: fixture
planning:
  resolution: 0.001
  time_limit: 30
