# TakeOut (paper section IV): the ring starts hooked around hole_a's top rim and must come off.
# Poses are in the card frame (x width, y up, z normal; docs/scenario-format.md):
# "x,y,z:ROT" composes rotations about the card axes in degrees, or give [x,y,z,qw,qx,qy,qz].
name: takeout
problem: TakeOut
description: Take the ring, hooked around the rim above hole_a, off the card.
scene_model: ../models/scene.xml
object_model: ../models/puzzle/ring_card.xml
roadmap: roadmaps/ring_card.yaml
card_pose: [0.65, 0.0, 0.95, 0.5, 0.5, 0.5, 0.5]
ring:
  start: "-0.08,0.08,0:x20y90z180"     # hooked around hole_a, gap turned 20 deg from the card
  goal: "-0.08,0.02,-0.22:x-90"        # free, lying flat in front of the card (robot side)
  start_support: fixture
  goal_support: fixture
planning:
  resolution: 0.001
  time_limit: 30
