#include "exec/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plan/holding.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::exec {
namespace {

// Weld `eq` set to hold body1 at p1 and body2 at p2 (world poses), and activated.
void weldAt(mjModel* m, int eq, const sim::Pose& p1, const sim::Pose& p2) {
  const int b2 = m->eq_obj2id[eq];
  // The anchor (where the position part acts) is the origin of the moving body: body2, unless
  // body2 is the world. For a soft weld this matters: an anchor at the world origin, 1 m away,
  // turns the weld's small angular compliance into millimetres of ring sag.
  const sim::Pose anchor = b2 == 0 ? p1 : p2;
  const Eigen::Vector3d in2 = p2.inverse() * anchor.p, in1 = p1.inverse() * anchor.p;
  const Eigen::Quaterniond rel = (p1.q.conjugate() * p2.q).normalized();  // body2 in body1's frame
  mjtNum* data = m->eq_data + mjNEQDATA * eq;
  for (int i = 0; i < 3; ++i) data[i] = in2[i];
  for (int i = 0; i < 3; ++i) data[3 + i] = in1[i];
  data[6] = rel.w();
  data[7] = rel.x();
  data[8] = rel.y();
  data[9] = rel.z();
  m->eq_active[eq] = 1;
}

int requireWeld(mjModel* m, const char* name, const std::string& where) {
  const int eq = sim::requireId(m, mjOBJ_EQUALITY, name, where);
  if (m->eq_type[eq] != mjEQ_WELD) throw InputError(where, std::string("equality '") + name + "'", "is not a weld");
  m->eq_active[eq] = 0;
  return eq;
}

void requirePads(const ExecScene& scene, const std::string& where) {
  for (std::size_t a = 0; a < 2; ++a)
    for (int g : scene.pads[a])
      if (g < 0)
        throw InputError(where, std::string("geom '") + (a == 0 ? "r" : "l") + "_gripper_*_finger_tip_pad'",
                         "missing: grasps need the fingertip pads");
}

const char* armWord(plan::Arm a) { return a == plan::Arm::Right ? "right" : "left"; }

bool ringGeom(const mjModel* m, const ExecScene& scene, int g) { return m->geom_bodyid[g] == scene.puzzle.ringBody; }

}  // namespace

std::string graspModeName(GraspMode g) { return g == GraspMode::Friction ? "friction" : "weld"; }

GraspMode parseGraspMode(const std::string& word, const std::string& where, const std::string& field) {
  if (word == "friction") return GraspMode::Friction;
  if (word == "weld") return GraspMode::Weld;
  throw InputError(where, field, "unknown grasp mode '" + word + "' (friction, weld)");
}

void weldAtCurrentPose(mjModel* m, const mjData* d, int eq) {
  weldAt(m, eq, bodyPose(d, m->eq_obj1id[eq]), bodyPose(d, m->eq_obj2id[eq]));
}

std::array<double, 2> padDistances(mjModel* m, const mjData* d, mjData* scratch, const ExecScene& scene, plan::Arm a,
                                   double reach) {
  const std::array<int, 2>& pads = scene.padsOf(a);
  const double inf = std::numeric_limits<double>::infinity();
  std::array<double, 2> out{inf, inf};
  std::array<mjtNum, 2> margin{};
  for (std::size_t k = 0; k < 2; ++k) {
    margin[k] = m->geom_margin[pads[k]];
    m->geom_margin[pads[k]] = reach;
  }
  mju_copy(scratch->qpos, d->qpos, m->nq);
  mju_copy(scratch->mocap_pos, d->mocap_pos, 3 * m->nmocap);
  mju_copy(scratch->mocap_quat, d->mocap_quat, 4 * m->nmocap);
  mj_kinematics(m, scratch);
  mj_comPos(m, scratch);
  mj_collision(m, scratch);
  for (std::size_t k = 0; k < 2; ++k) m->geom_margin[pads[k]] = margin[k];
  for (int c = 0; c < scratch->ncon; ++c) {
    const mjContact& con = scratch->contact[c];
    for (std::size_t k = 0; k < 2; ++k) {
      const bool pair = (con.geom1 == pads[k] && ringGeom(m, scene, con.geom2)) ||
                        (con.geom2 == pads[k] && ringGeom(m, scene, con.geom1));
      if (pair && con.dist <= reach) out[k] = std::min(out[k], static_cast<double>(con.dist));
    }
  }
  return out;
}

bool padsOnRing(const mjModel* m, const mjData* d, const ExecScene& scene, plan::Arm a) {
  const std::array<int, 2>& pads = scene.padsOf(a);
  bool touch[2] = {false, false};
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist > 0) continue;
    for (std::size_t k = 0; k < 2; ++k)
      if ((con.geom1 == pads[k] && ringGeom(m, scene, con.geom2)) ||
          (con.geom2 == pads[k] && ringGeom(m, scene, con.geom1)))
        touch[k] = true;
  }
  return touch[0] && touch[1];
}

// ------------------------------------------------------------------ supports (both modes)

RingConstraints::RingConstraints(mjModel* m, const ExecScene& scene, const std::string& where)
    : m_(m), scene_(scene), fixture_(requireWeld(m, "ring_fixture", where)) {}

void RingConstraints::fixtureAtStart(const mjData* d, plan::Support startSupport) {
  if (startSupport == plan::Support::Fixture) weldAtCurrentPose(m_, d, fixture_);
}

void RingConstraints::fixtureAtGoal(const mjData* d, bool toSupport, plan::Support goalSupport) {
  if (toSupport && goalSupport == plan::Support::Fixture) weldAtCurrentPose(m_, d, fixture_);
}

void RingConstraints::fixtureAt(const sim::Pose& ring) { weldAt(m_, fixture_, ring, sim::Pose{}); }

bool RingConstraints::contactAllowed(int b1, int b2, plan::Holder holder) const {
  const int ring = scene_.puzzle.ringBody;
  for (plan::Arm a : {plan::Arm::Right, plan::Arm::Left}) {
    if (!plan::holds(holder, a)) continue;
    if ((scene_.inHand(a, b1) && b2 == ring) || (scene_.inHand(a, b2) && b1 == ring)) return true;
  }
  return false;
}

// ------------------------------------------------------------------ weld grasps

WeldConstraints::WeldConstraints(mjModel* m, const ExecScene& scene, const std::string& where, GripOptions o)
    : RingConstraints(m, scene, where), o_(o) {
  grasp_ = {requireWeld(m, "grasp_right", where), requireWeld(m, "grasp_left", where)};
  requirePads(scene, where);
}

void WeldConstraints::start(const mjData* d, plan::Support startSupport) { fixtureAtStart(d, startSupport); }

std::string WeldConstraints::grasp(const mjData* d, plan::Arm a) {
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  if (!scratch_) scratch_ = sim::makeData(m_);
  const std::array<double, 2> gap = padDistances(m_, d, scratch_.get(), scene_, a, o_.padTolerance);
  if (std::isfinite(gap[0]) && std::isfinite(gap[1])) {
    weldAtCurrentPose(m_, d, grasp_[i]);
    welded_[i] = true;
    fixtureOff();
    return "";
  }
  // No weld: the ring stays where its support (or the other gripper) has it.
  welded_[i] = false;
  std::string which = !std::isfinite(gap[0]) && !std::isfinite(gap[1]) ? "both pads" : !std::isfinite(gap[0]) ? "the l pad" : "the r pad";
  return std::string("grasp without contact: ") + armWord(a) + " gripper at t = " + fmt("%.3f", d->time) +
         " s, " + which + " more than " + fmt("%.1f", o_.padTolerance * 1e3) + " mm from the tube (no weld made)";
}

void WeldConstraints::release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) {
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  m_->eq_active[grasp_[i]] = 0;
  welded_[i] = false;
  fixtureAtGoal(d, toSupport, goalSupport);
}

std::string WeldConstraints::ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) {
  if (holder == plan::Holder::None) {
    fixtureAt(ring);
    return "";
  }
  // One gripper holds (a push waits out hand-offs) and the ring is already where the slip put
  // it: the weld is made again there, if both pads still touch the tube.
  const plan::Arm a = holder == plan::Holder::Left ? plan::Arm::Left : plan::Arm::Right;
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  if (!welded_[i]) return "";
  const std::array<double, 2> gap = padDistances(m_, d, scratch_.get(), scene_, a, o_.padTolerance);
  if (std::isfinite(gap[0]) && std::isfinite(gap[1])) {
    weldAtCurrentPose(m_, d, grasp_[i]);
    return "";
  }
  m_->eq_active[grasp_[i]] = 0;
  welded_[i] = false;
  return std::string("grasp without contact: ") + armWord(a) + " gripper at t = " + fmt("%.3f", d->time) +
         " s, a pad more than " + fmt("%.1f", o_.padTolerance * 1e3) + " mm from the tube after the slip (weld off)";
}

// ------------------------------------------------------------------ friction grasps

FrictionConstraints::FrictionConstraints(mjModel* m, const ExecScene& scene, const std::string& where, GripOptions o)
    : RingConstraints(m, scene, where), o_(o) {
  requirePads(scene, where);
  for (std::size_t a = 0; a < 2; ++a)
    if (scene.gripperActuator[a] < 0)
      throw InputError(where, std::string("joint '") + (a == 0 ? "r" : "l") + "_gripper_l_finger_joint'",
                       "has no actuator: friction grasps need the gripper servo");
  // The other weld equalities of the scene stay off: nothing but contact holds the ring.
  for (const char* name : {"grasp_right", "grasp_left"}) {
    const int eq = mj_name2id(m, mjOBJ_EQUALITY, name);
    if (eq >= 0) m->eq_active[eq] = 0;
  }
}

void FrictionConstraints::start(const mjData* d, plan::Support startSupport) { fixtureAtStart(d, startSupport); }

std::string FrictionConstraints::grasp(const mjData* d, plan::Arm a) {
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  shut_[i] = true;
  shutAt_[i] = d->time;
  return "";
}

bool FrictionConstraints::gripStands(const mjModel* m, const mjData* d, plan::Arm a) const {
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  if (d->time - shutAt_[i] < o_.shutRamp - 1e-9) return false;  // the squeeze still grows
  const int dof = scene_.gripperDof[i];
  return padsOnRing(m, d, scene_, a) && std::abs(d->qvel[dof]) < o_.stillSpeed;
}

void FrictionConstraints::gripStood(const mjData*, plan::Arm) { fixtureOff(); }

void FrictionConstraints::command(mjData* d) const {
  for (std::size_t a = 0; a < 2; ++a) {
    if (!shut_[a]) continue;
    // d->ctrl holds the plan's finger value (the servos' command of this step).
    mjtNum& ctrl = d->ctrl[scene_.gripperActuator[a]];
    const double u = o_.shutRamp > 0 ? std::min(1.0, (d->time - shutAt_[a]) / o_.shutRamp) : 1.0;
    ctrl += u * (o_.shutCommand - ctrl);
  }
}

void FrictionConstraints::release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) {
  shut_[static_cast<std::size_t>(plan::index(a))] = false;
  fixtureAtGoal(d, toSupport, goalSupport);
}

std::string FrictionConstraints::ringMoved(const mjData*, plan::Holder holder, const sim::Pose& ring) {
  // Held: the ring is already where the slip put it, between the shut pads.
  if (holder == plan::Holder::None) fixtureAt(ring);
  return "";
}

}  // namespace tangle::exec
