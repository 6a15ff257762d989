#include "planner/robot/ik.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>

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
  int polishLeft = -1;  // iterations of polish left once converged (-1: not yet converged)
  double bestError = 0;
  std::array<double, 7> best{};
  for (r.iterations = 0;; ++r.iterations) {
    const bool atLimit = r.iterations >= o.maxIterations;
    // The Jacobian only where a step may follow (a convergence at the limit may still polish).
    const bool mayStep = polishLeft < 0 ? !atLimit || o.polishIterations > 0 : polishLeft > 0;
    const ArmChain::Result k = arm.chain.evaluate(d->qpos, mayStep);
    const Eigen::Vector3d ep = target.p - k.tool.p;
    const Eigen::AngleAxisd aa(target.q * k.tool.q.conjugate());  // world-frame rotation error
    Eigen::Vector3d er = aa.angle() * aa.axis();
    if (aa.angle() > M_PI) er = (aa.angle() - 2 * M_PI) * aa.axis();
    const double pe = ep.norm(), re = er.norm();
    if (polishLeft < 0) {
      r.positionError = pe;
      r.rotationError = re;
      if (pe <= o.positionTolerance && re <= o.rotationTolerance) {
        r.converged = true;
        if (o.polishIterations <= 0) return r;
        polishLeft = o.polishIterations;
      } else if (atLimit) {
        return r;
      }
    }
    if (polishLeft >= 0) {
      // Keep the best configuration seen (error in tolerance units): a clamped joint may stall it.
      const double score = std::max(pe / o.positionTolerance, re / o.rotationTolerance);
      if (polishLeft == o.polishIterations || score < bestError) {
        bestError = score;
        r.positionError = pe;
        r.rotationError = re;
        for (int i = 0; i < 7; ++i) best[static_cast<size_t>(i)] = d->qpos[arm.qposAdr[i]];
      }
      if ((pe <= o.polishPositionTolerance && re <= o.polishRotationTolerance) || polishLeft == 0) {
        for (int i = 0; i < 7; ++i) d->qpos[arm.qposAdr[i]] = best[static_cast<size_t>(i)];
        return r;
      }
      --polishLeft;
    }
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
