#include "planner/robot/ik.hpp"

#include <Eigen/Dense>
#include <algorithm>

namespace tangle::planner {

sim::Pose toolPose(const mjData* d, const ArmInfo& arm) {
  const int s = arm.toolSite;
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->site_xmat[9 * s + 3 * r + c];
  return {Eigen::Vector3d(d->site_xpos[3 * s], d->site_xpos[3 * s + 1], d->site_xpos[3 * s + 2]),
          Eigen::Quaterniond(R).normalized()};
}

IkResult solveIk(mjData* d, const ArmInfo& arm, const sim::Pose& target, const IkOptions& o) {
  IkResult r;
  for (r.iterations = 0;; ++r.iterations) {
    const bool last = r.iterations >= o.maxIterations;
    const ArmChain::Result k = arm.chain.evaluate(d->qpos, !last);
    const Eigen::Vector3d ep = target.p - k.tool.p;
    const Eigen::AngleAxisd aa(target.q * k.tool.q.conjugate());  // world-frame rotation error
    Eigen::Vector3d er = aa.angle() * aa.axis();
    if (aa.angle() > M_PI) er = (aa.angle() - 2 * M_PI) * aa.axis();
    r.positionError = ep.norm();
    r.rotationError = er.norm();
    if (r.positionError <= o.positionTolerance && r.rotationError <= o.rotationTolerance) {
      r.converged = true;
      return r;
    }
    if (last) return r;
    const Eigen::Matrix<double, 6, 7>& J = k.jacobian;
    Eigen::Matrix<double, 6, 1> e;
    e << ep, er;
    const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + o.damping * o.damping * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, 7, 1> dq = J.transpose() * A.ldlt().solve(e);
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > o.maxStep) dq *= o.maxStep / big;
    for (int i = 0; i < 7; ++i) {
      double& q = d->qpos[arm.qposAdr[i]];
      q = std::clamp(q + dq[i], arm.lower[i], arm.upper[i]);
    }
  }
}

}  // namespace tangle::planner
