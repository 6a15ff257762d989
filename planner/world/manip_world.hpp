#pragma once
// The level-2 world: the robot scene with the scenario's card pose and obstacles, the PR2's arms,
// the grasp set, and the collision checks level 2 needs.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/robot/robot.hpp"
#include "planner/grasp/grasp_set.hpp"
#include "planner/scenario.hpp"
#include "sim/collision.hpp"
#include "sim/puzzle.hpp"

namespace tangle::planner {

// Clearances of level 2 (documented in docs/manipulation.md). While the ring is dragged along
// its path (1 mm steps) states keep 0.5 mm clear, like level 1. Free arm motions are checked
// every 0.005 rad of joint motion and keep 3 mm clear: a link point 1 m out moves at most
// 2.5 mm between two checks, so the motion between them cannot touch.
inline constexpr double kFollowClearance = 0.0005;
inline constexpr double kTransitClearance = 0.003;
// Fingers opening or closing at a grasp may graze what is next to the tube (the card they hold
// the ring against) by this much, no deeper: half the 0.5 mm a plan replay tolerates.
inline constexpr double kFingerContactTolerance = 0.00025;
// Constraint rows of the checkers' models: none are made (no mj_makeConstraint), and njmax sizes
// several arrays of every mjData, efc_AR quadratically.
inline constexpr int kCheckerNjmax = 1;

// A resting start's lift on a level-2 path (docs/physics.md, "Supports"): path[0 .. liftEnd],
// from where physics settled the ring to the nearest free pose. There, and only there, the ring
// may touch its supports (the card, the table) up to `liftDepth`; everywhere else the follow
// check is the usual one. Default: no lift.
struct SupportSegments {
  int liftEnd = -1;
  double liftDepth = 0;  // m
  // The ring-support depth allowed at path step k; < 0: none (the usual clearance).
  double depthAt(int k) const { return k <= liftEnd ? liftDepth : -1; }
};

class ManipWorld {
 public:
  // Takes the scenario's compiled scene (planner/scene_models.hpp; obstacles in it) and puts the
  // card at `cardPose` (world; null: where the model has it). Writes the model to `savedXml` if
  // given (the exact model the plan is made on, via mj_saveLastXML: MuJoCo must have parsed
  // nothing since the scene).
  ManipWorld(const Scenario& s, sim::ModelPtr scene, const sim::Pose* cardPose, const std::string& savedXml = "");

  const mjModel* model() const { return model_.get(); }
  const Robot& robot() const { return *robot_; }
  const sim::Puzzle& puzzle() const { return puzzle_; }
  const std::vector<Grasp>& grasps() const { return grasps_; }
  const sim::Pose& cardPose() const { return card_; }
  const std::vector<double>& homeQpos() const { return home_; }
  // An mjData for kinematics and IK scratch work on model(): made on the follow checker's copy
  // (same structure, 1 MB stack instead of the scene's 44 MB, which mj_makeData would zero).
  sim::DataPtr scratchData() const { return sim::makeData(follow_->model()); }

  // Follow checks: everything at 0.5 mm clearance except the holding gripper(s) and the ring.
  // `supportDepth` >= 0 (a support segment, SupportSegments::depthAt): the ring may touch its
  // supports (supportBodies()) up to that depth (m); every other pair is checked as always.
  sim::CheckResult checkFollow(const std::vector<double>& qpos, std::optional<Arm> holder, bool bothHold = false,
                               double supportDepth = -1) const;
  // The bodies a resting ring may lie on: the card and the scene's `table` (when it has one).
  const std::vector<int>& supportBodies() const { return supportBodies_; }
  // Free motion of `moving`: only pairs involving its arm bodies count (the rest is static and was
  // checked when it got there), at 3 mm clearance; `touchRing` lets its gripper touch the ring.
  // `fine`: 0.5 mm clearance, for tool-frame lines stepped 0.5 mm (approach / back-off), where
  // the gripper must come close to the card and the ring.
  sim::CheckResult checkTransit(const std::vector<double>& qpos, Arm moving, bool touchRing = false,
                                bool fine = false) const;
  // Fingers of `moving` opening or closing at a grasp (its gripper may touch the ring): contact
  // up to kFingerContactTolerance deep, checked at the plan's finger samples and the midpoints
  // between them (the states a replay checks). Not the follow clearance: a hold keeps its
  // fingertips 0.5 mm off the card, and opening them swings the tips toward it.
  sim::CheckResult checkFingers(const std::vector<double>& qpos, Arm moving) const;
  std::string describeFollow(const sim::CheckResult& r) const { return follow_->describe(r); }
  std::string describeTransit(const sim::CheckResult& r) const { return transit_->describe(r); }

  void setRing(std::vector<double>& qpos, const sim::Pose& world) const { puzzle_.setRingPose(qpos, world); }

 private:
  sim::ModelPtr model_;
  std::unique_ptr<Robot> robot_;
  sim::Puzzle puzzle_;
  std::vector<Grasp> grasps_;
  sim::Pose card_;
  std::vector<double> home_;
  std::unique_ptr<sim::CollisionChecker> follow_, transit_, contact_;
  // [holder: 0 right, 1 left, 2 both, 3 none]
  std::vector<sim::ContactAllowance> followAllow_;
  // The same with the ring on its supports allowed; and everything allowed but ring-support
  // (to measure that contact's depth with contact_).
  std::vector<sim::ContactAllowance> followOnSupportAllow_;
  std::unique_ptr<sim::ContactAllowance> supportOnly_;
  std::vector<int> supportBodies_;
  // [moving side][touch ring]
  std::vector<sim::ContactAllowance> transitAllow_;
};

}  // namespace tangle::planner
