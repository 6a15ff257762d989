#include "planner/robot/robot.hpp"

#include <cmath>

#include "sim/collision.hpp"
#include "sim/error.hpp"

namespace tangle::planner {

namespace {
const char* kArmJoints[7] = {"shoulder_pan_joint", "shoulder_lift_joint", "upper_arm_roll_joint", "elbow_flex_joint",
                             "forearm_roll_joint", "wrist_flex_joint", "wrist_roll_joint"};
const char* kFingerJoints[4] = {"gripper_l_finger_joint", "gripper_l_finger_tip_joint", "gripper_r_finger_joint",
                                "gripper_r_finger_tip_joint"};
}  // namespace

Robot::Robot(const mjModel* m, const std::string& where) : m_(m) {
  for (Arm s : {Arm::Right, Arm::Left}) {
    ArmInfo& a = arms_[static_cast<std::size_t>(plan::index(s))];
    a.side = s;
    const std::string p = s == Arm::Right ? "r_" : "l_";
    for (int i = 0; i < 7; ++i) {
      const int j = sim::requireId(m, mjOBJ_JOINT, p + kArmJoints[i], where);
      a.joint[i] = j;
      a.qposAdr[i] = m->jnt_qposadr[j];
      a.dofAdr[i] = m->jnt_dofadr[j];
      a.continuous[i] = !m->jnt_limited[j];
      a.lower[i] = a.continuous[i] ? -1e9 : m->jnt_range[2 * j];
      a.upper[i] = a.continuous[i] ? 1e9 : m->jnt_range[2 * j + 1];
    }
    for (int i = 0; i < 4; ++i)
      a.fingerQposAdr[i] = m->jnt_qposadr[sim::requireId(m, mjOBJ_JOINT, p + kFingerJoints[i], where)];
    a.toolSite = sim::requireId(m, mjOBJ_SITE, p + "gripper_tool_frame", where);
    a.chain = ArmChain(m, a.toolSite, a.qposAdr, where);
    a.palmBody = sim::requireId(m, mjOBJ_BODY, p + "gripper_palm_link", where);
    a.gripperBodies = sim::subtreeBodies(m, a.palmBody);
    a.armBodies = sim::subtreeBodies(m, sim::requireId(m, mjOBJ_BODY, p + "shoulder_pan_link", where));
  }
}

double Robot::fingerAngleForGap(double gap) {
  // Fact sheet: gap(theta) = 2 (0.01 + 0.09137 sin(theta) + 0.00495 cos(theta) - 0.0158); invert by bisection.
  auto g = [](double t) { return 2 * (0.01 + 0.09137 * std::sin(t) + 0.00495 * std::cos(t) - 0.0158); };
  double lo = 0, hi = 0.548;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < gap ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::array<double, 7> Robot::getArm(const std::vector<double>& qpos, Arm s) const {
  std::array<double, 7> q{};
  for (int i = 0; i < 7; ++i) q[i] = qpos[arm(s).qposAdr[i]];
  return q;
}

void Robot::setArm(std::vector<double>& qpos, Arm s, const std::array<double, 7>& q) const {
  for (int i = 0; i < 7; ++i) qpos[arm(s).qposAdr[i]] = q[i];
}

void Robot::setFingers(std::vector<double>& qpos, Arm s, double angle) const {
  for (int adr : arm(s).fingerQposAdr) qpos[adr] = angle;
}

double Robot::fingers(const std::vector<double>& qpos, Arm s) const { return qpos[arm(s).fingerQposAdr[0]]; }

std::array<double, 7> Robot::keyArm(const std::string& key, Arm s) const {
  const int k = sim::requireId(m_, mjOBJ_KEY, key, "scene");
  std::array<double, 7> q{};
  for (int i = 0; i < 7; ++i) q[i] = m_->key_qpos[k * m_->nq + arm(s).qposAdr[i]];
  return q;
}

std::vector<std::string> Robot::planJointNames() const {
  std::vector<std::string> names;
  for (Arm s : {Arm::Right, Arm::Left})
    for (int j : arm(s).joint) names.push_back(mj_id2name(m_, mjOBJ_JOINT, j));
  for (Arm s : {Arm::Right, Arm::Left})
    for (int i = 0; i < 4; ++i)
      names.push_back(std::string(s == Arm::Right ? "r_" : "l_") + kFingerJoints[i]);
  return names;
}

std::vector<int> Robot::planQposAdr() const {
  std::vector<int> adr;
  for (Arm s : {Arm::Right, Arm::Left})
    for (int a : arm(s).qposAdr) adr.push_back(a);
  for (Arm s : {Arm::Right, Arm::Left})
    for (int a : arm(s).fingerQposAdr) adr.push_back(a);
  return adr;
}

}  // namespace tangle::planner
