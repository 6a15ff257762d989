#pragma once
// Makes a grasping arm drag the ring along its path: IK at every path pose, seeded from the
// previous one, checked for convergence, joint jumps and collisions (paper section III-B).
#include <array>
#include <string>
#include <vector>

#include "plan/plan.hpp"
#include "planner/robot/ik.hpp"
#include "planner/world/manip_world.hpp"

namespace tangle::planner {

// A per-step joint change above this is a "jump": the plan's own bound between samples.
inline constexpr double kMaxFollowJointStep = plan::kMaxJointStep;
// A held ring must stay this close to its grasp pose in the tool (the polished IK's error, see
// withGripPolish): where the arm cannot (a joint at its limit, near a singularity) the hold ends,
// rather than let the ring move up to the IK tolerance in the hand at that sample.
inline constexpr double kHoldPositionError = 1e-4;
inline constexpr double kHoldRotationError = 1e-3;

struct FollowResult {
  int last = -1;            // last path index held (>= from when the start itself is valid)
  std::vector<ArmQ> q;      // holder arm configuration at path[from .. last]
  std::string stop;         // why it stopped before the end ("" if it reached the end)
};

// `state` is the full qpos at path[from] with the holder arm already at its grasp configuration
// (its fingers closed) and the other arm where it will stay. Follows up to index `to` (inclusive).
// `supports`: where on the path the ring may touch its supports (a lift, a set-down).
FollowResult followPath(const ManipWorld& w, mjData* d, Arm holder, const Grasp& g,
                        const std::vector<sim::Pose>& path, int from, int to, std::vector<double> state,
                        const SupportSegments& supports = {});

// IK for grasp `g` on the ring at `ring` (world), seeded from the arm's values in `state`.
// On success writes the arm configuration into `state` and returns true.
bool graspIk(const ManipWorld& w, mjData* d, Arm arm, const Grasp& g, const sim::Pose& ring, std::vector<double>& state);

}  // namespace tangle::planner
