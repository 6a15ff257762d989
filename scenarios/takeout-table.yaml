# TakeOut on real supports (issue 13 item 3, docs/physics.md "Supports"): the ring starts hooked
# on hole_a's rim where physics lets it hang, and ends lying on the table (models/scene.xml, body
# `table`, a 200 x 50 mm rail with its top at z 0.61, world frame). Poses are in the card frame
# (docs/scenario-format.md); the table is a world body, so with another card_pose this goal is
# no longer over the table (the solve then reports "nothing under it to rest on").
name: takeout-table
problem: TakeOut
description: Take the ring, hanging on the rim above hole_a, off the card and lay it on the table.
scene_model: ../models/scene.xml
object_model: ../models/puzzle/ring_card.xml
roadmap: roadmaps/ring_card.yaml
card_pose: [0.65, 0.0, 0.95, 0.5, 0.5, 0.5, 0.5]
ring:
  start: "-0.08,0.08,0:x20y90z180"     # released here, it hangs on the rim 50.8 mm lower
  goal: "-0.10,-0.333,-0.17:x-90z-90"  # flat across the table's rail, gap towards the card, 1 mm above it
  support: real
planning:
  resolution: 0.001
  time_limit: 30
