#pragma once
// The named parts of the robot scene the executor works with, resolved once per run: the
// puzzle, each gripper's palm, tool site and hand bodies, and what every body is (for the
// penetration report and the push checks).
#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "plan/holding.hpp"
#include "sim/pose.hpp"
#include "sim/puzzle.hpp"

namespace tangle::exec {

// Body categories of the penetration report, in the order pairs are named ("robot-ring").
enum Category { kOther = 0, kRobot, kRing, kCard, kObstacle };
const char* categoryName(int c);

struct ExecScene {
  // Throws InputError(where, ...) naming a missing part.
  ExecScene(const mjModel* m, const std::string& where);

  sim::Puzzle puzzle;
  std::array<int, 2> palm{}, toolSite{};   // per arm (plan::index)
  std::vector<int> category;               // per body
  std::array<std::vector<char>, 2> hand;   // per arm: 1 for the palm's subtree (palm, fingers)
  int ringDof = -1;
  // Per arm: the two fingertip pad geoms (-1 when the model has none) and the gripper's actuator
  // (on <s>_gripper_l_finger_joint, -1 when missing): what friction grasps and the weld's contact
  // check work with.
  std::array<std::array<int, 2>, 2> pads{{{-1, -1}, {-1, -1}}};
  std::array<int, 2> gripperActuator{-1, -1}, gripperDof{-1, -1};

  int palmOf(plan::Arm a) const { return palm[static_cast<std::size_t>(plan::index(a))]; }
  const std::array<int, 2>& padsOf(plan::Arm a) const { return pads[static_cast<std::size_t>(plan::index(a))]; }
  bool inHand(plan::Arm a, int body) const { return hand[static_cast<std::size_t>(plan::index(a))][static_cast<std::size_t>(body)]; }
};

sim::Pose bodyPose(const mjData* d, int body);  // world (kinematics must be current)
sim::Pose sitePose(const mjData* d, int site);  // world (kinematics must be current)
// "ring_seg03 (ring)": geom and body names, for messages.
std::string geomLabel(const mjModel* m, int geom);
// printf of one number, for messages.
std::string fmt(const char* format, double v);

}  // namespace tangle::exec
