#pragma once
// The level-1 world: the object-only model (card, stand, ring, optional extra obstacles) with the
// card where the scenario puts it. Poses handed in and out are in the CARD frame.
#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "sim/collision.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

namespace tangle::planner {

class RingWorld {
 public:
  // Takes ownership of a compiled object-only model. `cardPose` (world) overrides the model's.
  // Validity requires `clearance` between the ring and everything else (see kPlanningClearance).
  RingWorld(sim::ModelPtr model, const std::string& where, const sim::Pose* cardPose = nullptr,
            double clearance = kPlanningClearance);

  // Checked states keep 0.5 mm clear of obstacles and consecutive checks move no ring point more
  // than the resolution (1 mm), so between two checks no point comes closer than
  // 0.5 mm - 1 mm / 2 = 0: the continuous motion is collision-free, not just its samples.
  static constexpr double kPlanningClearance = 0.0005;
  double clearance() const { return clearance_; }

  const mjModel* model() const { return model_.get(); }
  const sim::Puzzle& puzzle() const { return puzzle_; }
  const sim::Pose& cardPose() const { return card_; }
  // Radius bounding every ring point around its centre (centre line + tube).
  double ringRadius() const { return puzzle_.ring.centreRadius + puzzle_.ring.tubeRadius; }

  bool isValid(const sim::Pose& inCard) const;
  sim::CheckResult check(const sim::Pose& inCard) const;
  std::string describe(const sim::CheckResult& r) const { return checker_->describe(r); }
  std::array<int, 2> linking(const sim::Pose& inCard) const {
    return puzzle_.linking(model_.get(), card_ * inCard);
  }
  const std::string& geometryFingerprint() const { return fingerprint_; }
  bool hasExtraObstacles() const { return extraObstacles_; }
  // Number of collision checks made so far (all threads), and how many of them the bounding
  // test below decided without MuJoCo.
  long checks() const { return checks_.load(); }
  long farChecks() const { return farChecks_.load(); }

  // A ring farther than this (beyond clearance) from every other geom's bounding box is valid
  // without running MuJoCo (m). The bound is exact-conservative; the band only keeps the decision
  // clear of MuJoCo's own rounding.
  static constexpr double kFarBand = 0.001;

 private:
  sim::ModelPtr model_;
  sim::Puzzle puzzle_;
  sim::Pose card_;
  std::vector<double> qpos0_;
  std::unique_ptr<sim::CollisionChecker> checker_;
  std::string fingerprint_;
  double clearance_ = 0;
  bool extraObstacles_ = false;
  // Cheap exact-conservative pre-test (the ring-level analogue of sim's OBB contact prefilter):
  // every ring geom lies within ringBound_ of the ring body origin, every other geom inside its
  // box in obstacles_ (world frame; they never move, qpos0 is restored for each check). A ring
  // centre more than ringBound_ + clearance + kFarBand outside every box cannot be within the
  // clearance of anything, so the pose is valid without mj_kinematics / mj_collision.
  struct Box {
    Eigen::Vector3d centre, halfExtents;
    Eigen::Matrix3d rotation;
  };
  void prepareFarTest();
  bool farFromEverything(const sim::Pose& ringWorld) const;
  std::vector<Box> obstacles_;
  double ringBound_ = 0;
  bool farTest_ = false;  // off when some geom has no finite box (plane, height field)
  mutable std::atomic<long> checks_{0}, farChecks_{0};
};

}  // namespace tangle::planner
