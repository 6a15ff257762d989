#include "exec/constraints.hpp"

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

}  // namespace

void weldAtCurrentPose(mjModel* m, const mjData* d, int eq) {
  weldAt(m, eq, bodyPose(d, m->eq_obj1id[eq]), bodyPose(d, m->eq_obj2id[eq]));
}

WeldConstraints::WeldConstraints(mjModel* m, const ExecScene& scene, const std::string& where)
    : m_(m), scene_(scene) {
  grasp_ = {sim::requireId(m, mjOBJ_EQUALITY, "grasp_right", where),
            sim::requireId(m, mjOBJ_EQUALITY, "grasp_left", where)};
  fixture_ = sim::requireId(m, mjOBJ_EQUALITY, "ring_fixture", where);
  for (int eq : {grasp_[0], grasp_[1], fixture_}) {
    if (m->eq_type[eq] != mjEQ_WELD)
      throw InputError(where, std::string("equality '") + mj_id2name(m, mjOBJ_EQUALITY, eq) + "'", "is not a weld");
    m->eq_active[eq] = 0;
  }
}

void WeldConstraints::start(const mjData* d, plan::Support startSupport) {
  if (startSupport == plan::Support::Fixture) weldAtCurrentPose(m_, d, fixture_);
}

void WeldConstraints::grasp(const mjData* d, plan::Arm a) {
  weldAtCurrentPose(m_, d, grasp_[static_cast<std::size_t>(plan::index(a))]);
  m_->eq_active[fixture_] = 0;
}

void WeldConstraints::release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) {
  m_->eq_active[grasp_[static_cast<std::size_t>(plan::index(a))]] = 0;
  if (toSupport && goalSupport == plan::Support::Fixture) weldAtCurrentPose(m_, d, fixture_);
}

void WeldConstraints::ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) {
  if (holder == plan::Holder::None) {
    weldAt(m_, fixture_, ring, sim::Pose{});
    return;
  }
  // One gripper holds (a push waits out hand-offs): its weld takes the ring where it now is.
  const plan::Arm a = holder == plan::Holder::Left ? plan::Arm::Left : plan::Arm::Right;
  weldAt(m_, grasp_[static_cast<std::size_t>(plan::index(a))], bodyPose(d, scene_.palmOf(a)), ring);
}

bool WeldConstraints::contactAllowed(int b1, int b2, plan::Holder holder) const {
  const int ring = scene_.puzzle.ringBody;
  for (plan::Arm a : {plan::Arm::Right, plan::Arm::Left}) {
    if (!plan::holds(holder, a)) continue;
    if ((scene_.inHand(a, b1) && b2 == ring) || (scene_.inHand(a, b2) && b1 == ring)) return true;
  }
  return false;
}

}  // namespace tangle::exec
