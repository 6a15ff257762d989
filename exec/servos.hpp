#pragma once
// The robot's side of playback: every plan joint found in the model with its actuator, the
// reference q_plan(t) / q̇_plan(t) between samples, the position-servo commands with velocity
// feed-forward, and gravity compensation of the arms (exec/executor.hpp says why each).
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "plan/plan.hpp"

namespace tangle::exec {

// Where plan time t falls between the samples, for the linear reference: `seg` advances from its
// last value (never back). Before the first sample or past the last, b is null and a is held.
struct PlanPoint {
  const plan::Sample* a = nullptr;
  const plan::Sample* b = nullptr;
  double u = 0, span = 0;
  double q(size_t joint) const { return b ? a->q[joint] + u * (b->q[joint] - a->q[joint]) : a->q[joint]; }
  double v(size_t joint) const { return b && span > 0 ? (b->q[joint] - a->q[joint]) / span : 0.0; }
};
PlanPoint planPointAt(const plan::Plan& p, double t, size_t& seg);

struct Servo {
  int planIndex = -1;  // index into Plan::joints
  int qposAdr = -1, dofAdr = -1;
  int actuator = -1;   // -1: joint not driven (finger followers)
  double ffGain = 0;   // kv / kp for the velocity feed-forward
  int group = 0;       // 0 right arm, 1 left arm, 2 right gripper, 3 left gripper
};

class Servos {
 public:
  static constexpr const char* kGroupNames[4] = {"right_arm", "left_arm", "right_gripper", "left_gripper"};

  // Throws InputError(where, "joint '<name>'", ...) for a plan joint missing from the model or
  // without an actuator.
  Servos(const mjModel* m, const std::vector<std::string>& joints, bool velocityFeedforward, const std::string& where);

  const std::vector<Servo>& all() const { return servos_; }
  // The plan sample's joint values into qpos, and as the servos' commands.
  void place(mjData* d, const plan::Sample& s) const;

  // The reference at plan time `tr` (linear between samples, held before the first and after
  // the last); `still`: held with zero velocity (while a replan is pending). Advances the
  // current segment, which never goes back.
  void follow(const plan::Plan& p, double tr, bool still);
  size_t segment() const { return seg_; }
  void restartAt(size_t seg) { seg_ = seg; }  // after a splice kept samples [0, seg]
  double reference(size_t k) const { return qref_[k]; }
  void command(mjData* d) const;           // ctrl = q_ref + (kv/kp) q̇_ref
  void compensateGravity(mjData* d) const;  // qfrc_applied = qfrc_bias on the arm dofs

 private:
  std::vector<Servo> servos_;
  std::vector<int> armDofs_;
  std::vector<double> qref_, vref_;
  size_t seg_ = 0;
};

}  // namespace tangle::exec
