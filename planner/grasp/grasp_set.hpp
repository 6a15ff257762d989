#pragma once
// The finite grasp set of the paper (Fig. 6): per arm, 6 positions along the ring (away from the
// gap) x sideways / aligned x regular / flipped = 24 grasps, as ring-frame tool poses.
#include <string>
#include <vector>

#include "plan/vocabulary.hpp"
#include "sim/pose.hpp"
#include "sim/topology.hpp"

namespace tangle::planner {

using plan::GraspSet;  // which half-turn makes a grasp "flipped" (plan/vocabulary.hpp)

struct Grasp {
  int id = 0;                // 0..23: position * 4 + (aligned ? 2 : 0) + (flipped ? 1 : 0)
  int position = 0;          // 0..5 along the ring
  double angle = 0;          // where on the ring (rad from the gap's centre, about ring z): its capsule's middle
  bool aligned = false;      // approach axis normal to the ring plane (else in the plane)
  bool flipped = false;      // half a turn: about the approach, or (GraspSet::Faces, aligned) the tube
  sim::Pose ringToTool;      // tool frame in the ring frame: x = approach, y = finger closing
  double closedFinger = 0;   // finger joint angle holding the tube
  std::string name;          // e.g. "p2-aligned-flipped"
};

// Tool frame (PR2 gripper_tool_frame): x points out of the palm (the approach), the fingers close
// along y, so the tube runs along z through the tool origin, between the pads.
std::vector<Grasp> makeGraspSet(const sim::RingGeometry& ring, GraspSet set = GraspSet::Paper);

// Positions along the ring, spread evenly over the arc away from the gap (degrees from the gap);
// each grasp sits at the middle of the capsule that spans its angle.
inline constexpr double kGraspAnglesDeg[6] = {40, 96, 152, 208, 264, 320};

}  // namespace tangle::planner
