#pragma once
// Real supports (issue 13 item 3, docs/physics.md "Supports"): a resting end of a scenario is
// first placed by physics (the settle), then the solve plans from / to the nearest pose with the
// planner's clearance (the free pose) and joins the two with a straight lift / set-down on which
// the ring may touch its support.
#include <string>
#include <vector>

#include "planner/object/ring_world.hpp"
#include "planner/world/manip_world.hpp"
#include "sim/pose.hpp"

namespace tangle::planner {

// Tuning of the settle and the free-pose search (measurements in docs/physics.md).
namespace support_tuning {
inline constexpr double kRestSpeed = 0.001;   // m/s: at rest below this ...
inline constexpr double kRestSpin = 0.01;     // rad/s ... and this
inline constexpr double kRestFor = 0.2;       // s, both held this long
// s simulated at most (random hooked rings swinging on a rim still moved 0.5-2.9 mm/s after 3 s)
inline constexpr double kMaxSettleTime = 6.0;
// An unlinked ring's centre may move this far while it settles (a fall off a support moves
// farther or reaches the floor). A ring through a hole is not bounded: it cannot leave the card,
// and random hooked starts swing 100-165 mm as they come to hang (TakeOut's shipped one 84.9 mm).
inline constexpr double kMaxSettleTravel = 0.10;
// The deepest a settled ring may rest in its support: the plan format's bound on a lift's
// contact (1 mm, docs/plan-format.md) less kSupportDepthSlack. Deeper is physics wedging the
// tube into the card (seen at 4.0 mm), not a support.
inline constexpr double kMaxRestDepth = 0.00075;
// The free pose: translations of the settled pose in these steps up to kMaxLift.
inline constexpr double kLiftStep = 0.0005;
inline constexpr double kMaxLift = 0.04;
// A wedged ring (no translation frees it): turns about its own axes in these steps up to
// kMaxLiftTurn, each combined with the translations (CenterHook's start: docs/physics.md).
inline constexpr double kLiftTurnStep = 0.05;  // rad
inline constexpr double kMaxLiftTurn = 0.3;    // rad
// A lift / set-down lets the ring touch its support this much deeper than it rests.
inline constexpr double kSupportDepthSlack = 0.00025;
// The share of the time left after level 1 that level 2 gets on the direct route between the free
// poses when the route by the scenario's poses is there to try after it (two_level.cpp).
inline constexpr double kDirectRouteShare = 0.5;
// A resting goal is approached by a straight translation in the goal's orientation, along the
// free pose's offset from the settled pose, this long at most (FlipReinsert seed 1: level 1's
// last edge turned the ring 0.64 rad in its final 15 mm beside the card, and no grasp that can
// let go there kept its IK through the turn).
inline constexpr double kGoalApproach = 0.02;
// A resting goal whose free pose no grasp reaches (CenterHook's, flush against the card) is let
// go of where the scenario put it: the settle fell from there, and physics falls the same way.
// Only when that fall went no deeper into the support than this (the verdict's 1 mm less a
// margin; 0.63 mm for CenterHook's 38 mm fall on the stiff card, docs/physics.md).
inline constexpr double kMaxDropImpact = 0.00075;
// Lower on that fall is better (a shorter fall lands nearer and softer): poses of the fall with
// the planner's clearance, lowest first, at least kDropSpacing of ring-point travel apart, each
// let go of at rest in a settle of its own, until one lands within kDropLanding (m, rad x ring
// radius) of the settled goal no deeper than kMaxDropImpact; at most kDropTries settles.
inline constexpr double kDropSpacing = 0.003;
inline constexpr double kDropLanding = 0.001;
inline constexpr int kDropTries = 6;
}  // namespace support_tuning

// One end of the ring's path on a resting support. Poses in the card frame.
struct RestingEnd {
  bool resting = false;
  sim::Pose given, settled, free;
  double drop = 0, moved = 0, turned = 0;  // m (world z), m, rad: settled against given
  double restTime = 0;                     // s simulated until at rest
  double speed = 0, spin = 0;              // at the end of the settle
  double depth = 0;                        // deepest ring-support contact at rest (m)
  double impact = 0;                       // deepest ring-support contact during the settle (m)
  double lift = 0;                         // m of ring-point travel from settled to free
  std::vector<sim::Pose> way;              // settled .. free, steps <= kLiftStep of ring-point travel
  std::vector<sim::Pose> fall;             // the settle's poses, given .. settled, ~kLiftStep apart
  std::vector<sim::Pose> approach;         // a goal's: its approach's far end .. free (findGoalApproach)
  std::vector<std::string> touching;       // geoms of the support the settled ring touches
  std::string support;                     // the support's body name ("card", "table")
};

// Physics places the ring: the scene model of `w` (the plan's and the execution's), the robot at
// its start pose and held there, the ring free (no fixture), stepped from `given` (card frame)
// until at rest. Throws InputError(scenarioPath, field, ...) when it does not rest on a support
// (falls onto the floor, moves too far, touches the robot, never comes to rest).
RestingEnd settleRing(const ManipWorld& w, const std::vector<double>& robotStart, const sim::Pose& given,
                      const std::string& scenarioPath, const std::string& field);

// The nearest pose with the planner's clearance (level 1's world and level 2's follow check with
// the robot at `robotStart`), translating the settled pose along the card's +y, then other
// directions, in kLiftStep up to kMaxLift, whose straight line from the settled pose keeps the
// lift's rule; else the first such pose back along the way physics took it (the fall, reversed);
// else the nearest turn (kLiftTurnStep .. kMaxLiftTurn about the ring's axes) with a translation.
// Fills end.free, end.way and end.lift. Throws InputError(scenarioPath, field, ...) when none.
void findFreePose(RestingEnd& end, const RingWorld& ring, const ManipWorld& w, const std::vector<double>& robotStart,
                  const std::string& scenarioPath, const std::string& field);

// A resting goal's approach (after findFreePose): from the free pose on along its offset from
// the settled pose in kLiftStep steps, as far as kGoalApproach while every step has the planner's
// clearance (as findFreePose's). Fills end.approach (far end .. free); just the free pose when
// not one step is clear.
void findGoalApproach(RestingEnd& end, const RingWorld& ring, const ManipWorld& w, const std::vector<double>& robotStart);

// Poses of a resting goal's fall (end.fall, given .. settled) that level 1 and the follow check
// clear, lowest first, kDropSpacing apart: where the last release may let physics take it.
std::vector<sim::Pose> dropCandidates(const RestingEnd& end, const RingWorld& ring, const ManipWorld& w,
                                      const std::vector<double>& robotStart);

// Does the ring, let go of at rest at `from`, come to rest within kDropLanding of end.settled and
// no deeper than kMaxDropImpact on the way (a settle of its own)? `landed` gets that settle.
bool landsOnGoal(const RestingEnd& end, const sim::Pose& from, const ManipWorld& w, const std::vector<double>& robotStart,
                 RestingEnd& landed);

// The straight line from `a` to `b` (position linear, orientation slerp) in steps of at most
// `step` of ring-point travel (|dp| + radius * angle), both ends included.
std::vector<sim::Pose> straightLine(const sim::Pose& a, const sim::Pose& b, double step, double radius);

// The robot's start state (arms at `side`, fingers open) with the ring at `ringWorld`: what
// level 2 starts from (Search::run) and the settle holds.
std::vector<double> robotStartState(const ManipWorld& w, const sim::Pose& ringWorld);

}  // namespace tangle::planner

namespace tangle::planner {
// The geoms of the scene's static body `body` (and its subtree) as MJCF world bodies for level
// 1's object model (obstacle_support_<geom>), at their world poses in `w`'s scene.
std::string staticBodyXml(const ManipWorld& w, const std::string& body);
}  // namespace tangle::planner
