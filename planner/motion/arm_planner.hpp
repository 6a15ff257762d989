#pragma once
// Free motions of one arm in its 7-D joint space (OMPL RRTConnect), with the rest of the scene
// fixed, plus straight tool-frame lines (approach / back-off) by IK.
#include <ompl/base/PlannerTerminationCondition.h>

#include <cstdint>
#include <string>
#include <vector>

#include "plan/plan.hpp"
#include "planner/robot/robot.hpp"
#include "planner/world/manip_world.hpp"

namespace tangle::planner {

// Upper bounds of how far any point of the arm beyond each joint can be from that joint's axis
// (m): shoulder_pan, shoulder_lift, upper_arm_roll, elbow_flex, forearm_roll, wrist_flex,
// wrist_roll (fact-sheet link lengths plus the gripper, elbow or wrist bent). A joint change dq
// moves no point of the arm more than sweep(dq) = sum_i kLever[i] |dq_i|.
inline constexpr double kLever[7] = {1.1, 1.0, 0.65, 0.6, 0.3, 0.25, 0.1};
double sweep(const std::array<double, 7>& a, const std::array<double, 7>& b);
// Free arm motions are checked every 2 x transit clearance of sweep, so between two checks no
// point comes closer to anything than clearance - sweep / 2 = 0: the motion is collision-free.
inline constexpr double kTransitSweepStep = 2 * kTransitClearance;
// Tool lines (approach / back-off) are checked every 2 x 0.5 mm of sweep at 0.5 mm clearance.
inline constexpr double kFineSweepStep = 2 * kFollowClearance;
// A line's states between two that are clear by the transit clearance and at most this far apart
// (sweep along the line) are clear by the follow clearance without a check of their own.
inline constexpr double kCoverSweep = 2 * (kTransitClearance - kFollowClearance);
// Fine checks (coarse to fine) a line gets before the transit checks that cover the rest.
inline constexpr std::size_t kLineProbes = 8;
// RRTConnect iterations one arm plan may take. An arm problem with no path (the goal in a pocket
// the arm cannot enter) otherwise runs until the solve's time limit; a count, not a time, so the
// same seed gives the same plan on any machine.
inline constexpr unsigned kArmPlanIterations = 5000;

struct ArmPlan {
  bool ok = false;
  std::string why;
  std::vector<ArmQ> path;       // densified: consecutive configurations within kTransitSweepStep and 0.02 rad
  std::vector<ArmQ> waypoints;  // what `path` interpolates (start, planner vertices, goal)
  double planSeconds = 0;
};

// Plans `side` from `start` to `goal` with everything else as in `state`. Continuous joints
// live in a window of +-pi around their start value (every angle has one representative there),
// so the output is already unwrapped. `seed` seeds this plan's own random stream (and its
// simplification's): the result depends on it and the scene alone. The path is RRTConnect's
// own (the search may discard it); simplifyArmMotion later shortens the motions that are kept.
ArmPlan planArmMotion(const ManipWorld& w, Arm side, const std::vector<double>& state, const ArmQ& start,
                      const ArmQ& goal, const ompl::base::PlannerTerminationCondition& ptc, std::uint64_t seed);

// OMPL's reduceVertices + shortcutPath on a planned motion's waypoints, in the scene of
// `state` (as planArmMotion saw it), drawing from `seed`'s stream; the result is densified
// like planArmMotion's. Safe to run for several motions at once.
ArmPlan simplifyArmMotion(const ManipWorld& w, Arm side, const std::vector<double>& state,
                          const std::vector<ArmQ>& waypoints, std::uint64_t seed);

// Straight line of the tool from its pose at `state` along `dirInTool` (unit, in the tool's own
// frame; x is the approach axis): IK every 1 mm, states checked at 0.5 mm clearance for the
// moving arm every kFineSweepStep. It goes at least `minDist` and then on until a state is clear
// by the transit clearance (where a free motion may start), at most `maxDist`. Empty on failure.
std::vector<ArmQ> toolLine(const ManipWorld& w, mjData* d, Arm side, std::vector<double> state,
                           const Eigen::Vector3d& dirInTool, double minDist, double maxDist, bool touchRing);

}  // namespace tangle::planner
