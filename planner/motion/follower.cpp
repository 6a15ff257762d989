#include "planner/motion/follower.hpp"

#include <algorithm>
#include <cmath>

namespace tangle::planner {

bool graspIk(const ManipWorld& w, mjData* d, Arm arm, const Grasp& g, const sim::Pose& ring, std::vector<double>& state) {
  const mjModel* m = w.model();
  mju_copy(d->qpos, state.data(), m->nq);
  IkOptions o;
  o.maxIterations = 200;
  o = withGripPolish(o);
  const IkResult ik = solveIk(d, w.robot().arm(arm), ring * g.ringToTool, o);
  if (!ik.converged || ik.positionError > kHoldPositionError || ik.rotationError > kHoldRotationError) return false;
  for (int adr : w.robot().arm(arm).qposAdr) state[adr] = d->qpos[adr];
  return true;
}

FollowResult followPath(const ManipWorld& w, mjData* d, Arm holder, const Grasp& g, const std::vector<sim::Pose>& path,
                        int from, int to, std::vector<double> state, const SupportSegments& supports) {
  const mjModel* m = w.model();
  const ArmInfo& arm = w.robot().arm(holder);
  FollowResult r;
  w.setRing(state, path[from]);
  if (const auto c = w.checkFollow(state, holder, false, supports.depthAt(from)); !c.valid) {
    r.stop = "grasp configuration collides: " + w.describeFollow(c);
    return r;
  }
  r.last = from;
  r.q.push_back(w.robot().getArm(state, holder));
  IkOptions o;
  o.maxIterations = 20;
  o = withGripPolish(o);
  for (int i = from + 1; i <= to; ++i) {
    mju_copy(d->qpos, state.data(), m->nq);
    const IkResult ik = solveIk(d, arm, path[i] * g.ringToTool, o);
    if (!ik.converged) {
      r.stop = "IK did not converge";
      return r;
    }
    if (ik.positionError > kHoldPositionError || ik.rotationError > kHoldRotationError) {
      r.stop = "IK cannot keep the grasp to 0.1 mm / 0.001 rad";
      return r;
    }
    ArmQ q{};
    double jump = 0;
    for (int k = 0; k < 7; ++k) {
      q[k] = d->qpos[arm.qposAdr[k]];
      jump = std::max(jump, std::abs(q[k] - r.q.back()[k]));
    }
    if (jump > kMaxFollowJointStep) {
      r.stop = "joint-space jump";
      return r;
    }
    w.robot().setArm(state, holder, q);
    w.setRing(state, path[i]);
    if (const auto c = w.checkFollow(state, holder, false, supports.depthAt(i)); !c.valid) {
      r.stop = "collision: " + w.describeFollow(c);
      return r;
    }
    r.last = i;
    r.q.push_back(q);
  }
  return r;
}

}  // namespace tangle::planner
