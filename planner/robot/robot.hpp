#pragma once
// The PR2 as level 2 sees it in the compiled scene: per arm, its 7 joints (qpos/dof addresses,
// limits, which are continuous), its 4 finger joints, its tool site and its gripper bodies.
#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "plan/holding.hpp"
#include "planner/robot/arm_chain.hpp"
#include "sim/world.hpp"

namespace tangle::planner {

// The plan's arm (plan/vocabulary.hpp); plan::index, plan::other and plan::name go with it.
using plan::Arm;
// One arm's 7 joint values, shoulder_pan ... wrist_roll.
using ArmQ = std::array<double, 7>;

struct ArmInfo {
  Arm side;
  std::array<int, 7> joint{}, qposAdr{}, dofAdr{};
  std::array<double, 7> lower{}, upper{};
  std::array<bool, 7> continuous{};
  std::array<int, 4> fingerQposAdr{};  // l_finger, l_finger_tip, r_finger, r_finger_tip
  int toolSite = -1;
  ArmChain chain;                      // world -> tool site, for IK
  int palmBody = -1;
  std::vector<int> gripperBodies;      // palm subtree: palm, fingers, tips
  std::vector<int> armBodies;          // shoulder_pan subtree
};

class Robot {
 public:
  // Resolves the arms in `m`; throws InputError(where, ...) naming a missing joint/site/body.
  Robot(const mjModel* m, const std::string& where);

  const ArmInfo& arm(Arm s) const { return arms_[static_cast<std::size_t>(plan::index(s))]; }
  // Finger angle that leaves the pads on a tube of `diameter` (m), and fully open.
  static double fingerAngleForGap(double gap);
  // Open enough to pass a 12 mm tube with ~2 cm to spare a side (~0.055 m between the pads),
  // not wide open: fully open fingers sweep into the card when a grasp is near it.
  static constexpr double kFingerOpen = 0.3;

  ArmQ getArm(const std::vector<double>& qpos, Arm s) const;
  void setArm(std::vector<double>& qpos, Arm s, const ArmQ& q) const;
  void setFingers(std::vector<double>& qpos, Arm s, double angle) const;
  double fingers(const std::vector<double>& qpos, Arm s) const;
  // Arm joints of a named keyframe ("side", "tucked", "home").
  ArmQ keyArm(const std::string& key, Arm s) const;
  // Names of the joints in plan.json's q: 14 arm joints (right, left) then 8 finger joints.
  std::vector<std::string> planJointNames() const;
  std::vector<int> planQposAdr() const;

 private:
  const mjModel* m_;
  std::array<ArmInfo, 2> arms_;
};

}  // namespace tangle::planner
