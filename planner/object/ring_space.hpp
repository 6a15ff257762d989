#pragma once
// OMPL view of the ring: SE(3) in the card frame, validity from MuJoCo, and a motion validator
// whose step bounds the travel of every ring point (not OMPL's default state-space fraction).
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <climits>
#include <memory>

#include "planner/object/ring_world.hpp"
#include "planner/object/roadmap.hpp"

namespace tangle::planner {

// Tuning constants of level 1, in one place (docs/ring-planner.md explains each).
struct RingPlannerParams {
  // Max travel of any ring point between two collision checks along a motion (m). The gap leaves
  // 1 mm of play a side, so 1 mm steps cannot jump over a wall the card is thinner than.
  double resolution = 0.001;
  // Card-frame bounds of the ring centre (m).
  double boundLow[3] = {-0.45, -0.40, -0.35};
  double boundHigh[3] = {0.45, 0.45, 0.35};
  int nearestK = 10;                  // k of Algorithm 1 and of query connection (links checked lazily)
  double maxEdgeTravel = 0.25;        // longest edge tried while sampling (m of ring travel)
  int shortcutAttempts = 20;          // random shortcut tries per query (after a greedy pass)
  // A shortcut is collision-checked only if it shortens the path by at least this much ring travel
  // (m). Checking costs one collision check per mm of its sweep, so shortcuts that gain ~nothing
  // (e.g. skipping a roadmap vertex that coincides with the goal) are not worth their checks.
  double shortcutMinGain = 0.001;
  // Before the greedy pass spends long checks on shortcuts, each unknown segment of the route
  // (a link, or an untrusted roadmap edge) gets this many points of its bisection-order check:
  // a blocked one is usually caught here, before work that its re-route would waste.
  int probeChecks = 8;
  // When the straight links cannot join start and goal through the roadmap, grow a copy of it at
  // query time (Algorithm 1's RunPlanner) within the time left; false: fail at once, as before.
  bool growAtQuery = true;
  double densifyStep = 0.001;         // output path: ring point travel per pose (m) ...
  double densifyAngle = 0.01;         // ... and rotation per pose (rad)
};

sim::Pose stateToPose(const ompl::base::State* s);
void poseToState(const sim::Pose& p, ompl::base::State* s);

// Upper bound on how far any point within `radius` of the ring centre travels along
// interpolate(a, b, ·): sqrt((Δp·u)² + (|Δp⊥| + radius θ)²) with u the rotation axis (proof in
// ring_space.cpp). Never more than ringTravel, less when part of the translation is along the
// axis; it sets the number of checks of a motion (ringTravel stays the roadmap's metric).
double ringSweep(const sim::Pose& a, const sim::Pose& b, double radius);

// Straight SE(3) motion check from a to b (linear position, shortest slerp), checked every
// `resolution` of ring-point travel (ringSweep): b, then the interior points in bisection order (colliding
// middles are found first). `a` is the caller's (a path's previous pose, already checked).
bool checkRingMotion(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution);

// The interior points of the same check only, for callers that know both ends valid. `from` /
// `to` select a part of the fixed bisection order (point indices), so a cheap probe of the first
// few points — which find most collisions — can be resumed later without repeating them.
enum class MotionCheck { Invalid, Valid, Unfinished };
MotionCheck checkRingMotionInterior(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution,
                                    int from = 0, int to = INT_MAX);
sim::Pose interpolate(const sim::Pose& a, const sim::Pose& b, double t);

class RingMotionValidator : public ompl::base::MotionValidator {
 public:
  RingMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const RingWorld> world,
                      double resolution);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

 private:
  std::shared_ptr<const RingWorld> world_;
  double resolution_;
};

ompl::base::SpaceInformationPtr makeRingSpaceInformation(std::shared_ptr<const RingWorld> world,
                                                         const RingPlannerParams& params);

}  // namespace tangle::planner
