#include "exec/servos.hpp"

#include "sim/error.hpp"

namespace tangle::exec {
namespace {

int actuatorOnJoint(const mjModel* m, int joint) {
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == joint) return a;
  return -1;
}

double feedForwardGain(const mjModel* m, int a) {
  // <general biastype="affine" gainprm="kp" biasprm="0 -kp -kv">: force = kp·ctrl − kp·q − kv·q̇.
  if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_AFFINE) return 0;
  const double kp = m->actuator_gainprm[a * mjNGAIN];
  const double kv = -m->actuator_biasprm[a * mjNBIAS + 2];
  return kp > 0 && kv > 0 ? kv / kp : 0;
}

}  // namespace

Servos::Servos(const mjModel* m, const std::vector<std::string>& joints, bool velocityFeedforward,
               const std::string& where) {
  for (size_t k = 0; k < joints.size(); ++k) {
    const std::string& name = joints[k];
    const int jid = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (jid < 0) throw InputError(where, "joint '" + name + "'", "listed in the plan but not in the model");
    Servo s;
    s.planIndex = static_cast<int>(k);
    s.qposAdr = m->jnt_qposadr[jid];
    s.dofAdr = m->jnt_dofadr[jid];
    const bool right = name[0] == 'r';
    const bool arm = name.find("_gripper_") == std::string::npos;
    s.group = arm ? (right ? 0 : 1) : (right ? 2 : 3);
    // One finger joint per gripper is driven; the others follow by the model's couplings.
    const bool driven = arm || name.ends_with("_gripper_l_finger_joint");
    if (driven) {
      s.actuator = actuatorOnJoint(m, jid);
      if (s.actuator < 0) throw InputError(where, "joint '" + name + "'", "has no actuator");
      s.ffGain = velocityFeedforward ? feedForwardGain(m, s.actuator) : 0.0;
    }
    if (arm) armDofs_.push_back(s.dofAdr);
    servos_.push_back(s);
  }
  qref_.resize(servos_.size());
  vref_.resize(servos_.size());
}

void Servos::place(mjData* d, const plan::Sample& s) const {
  for (const Servo& sv : servos_) d->qpos[sv.qposAdr] = s.q[static_cast<size_t>(sv.planIndex)];
  for (const Servo& sv : servos_)
    if (sv.actuator >= 0) d->ctrl[sv.actuator] = s.q[static_cast<size_t>(sv.planIndex)];
}

PlanPoint planPointAt(const plan::Plan& p, double t, size_t& seg) {
  while (seg + 1 < p.samples.size() && p.samples[seg + 1].t <= t) ++seg;
  PlanPoint at;
  at.a = &p.samples[seg];
  if (seg + 1 < p.samples.size() && t >= at.a->t) {
    at.b = &p.samples[seg + 1];
    at.span = at.b->t - at.a->t;
    at.u = at.span > 0 ? (t - at.a->t) / at.span : 1.0;
  }
  return at;
}

void Servos::follow(const plan::Plan& p, double tr, bool still) {
  const PlanPoint at = planPointAt(p, tr, seg_);
  for (size_t k = 0; k < servos_.size(); ++k) {
    const size_t pi = static_cast<size_t>(servos_[k].planIndex);
    qref_[k] = at.q(pi);
    vref_[k] = still ? 0.0 : at.v(pi);
  }
}

void Servos::command(mjData* d) const {
  for (size_t k = 0; k < servos_.size(); ++k)
    if (servos_[k].actuator >= 0) d->ctrl[servos_[k].actuator] = qref_[k] + servos_[k].ffGain * vref_[k];
}

void Servos::compensateGravity(mjData* d) const {
  for (int dof : armDofs_) d->qfrc_applied[dof] = d->qfrc_bias[dof];
}

}  // namespace tangle::exec
