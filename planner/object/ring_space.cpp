#include "planner/object/ring_space.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

namespace tangle::planner {

namespace ob = ompl::base;

sim::Pose stateToPose(const ob::State* s) {
  const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  const auto& r = se3->rotation();
  const double xyzw[4] = {r.x, r.y, r.z, r.w};
  double wxyz[4];
  sim::quatOmplToMujoco(xyzw, wxyz);
  sim::Pose p;
  p.p = Eigen::Vector3d(se3->getX(), se3->getY(), se3->getZ());
  p.q = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized();
  return p;
}

void poseToState(const sim::Pose& p, ob::State* s) {
  auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  se3->setXYZ(p.p.x(), p.p.y(), p.p.z());
  const double wxyz[4] = {p.q.w(), p.q.x(), p.q.y(), p.q.z()};
  double xyzw[4];
  sim::quatMujocoToOmpl(wxyz, xyzw);
  auto& r = se3->rotation();
  r.x = xyzw[0];
  r.y = xyzw[1];
  r.z = xyzw[2];
  r.w = xyzw[3];
}

sim::Pose interpolate(const sim::Pose& a, const sim::Pose& b, double t) {
  return {a.p + t * (b.p - a.p), a.q.slerp(t, b.q).normalized()};  // Eigen slerp takes the short way
}

double ringSweep(const sim::Pose& a, const sim::Pose& b, double radius) {
  // Along interpolate(a, b, t) the orientation turns at constant rate θ about one fixed axis u
  // (shortest slerp) while the centre moves at Δp. A point r (|r| ≤ radius) from the centre
  // moves at Δp + θ u × r; u × r ⊥ u, so its speed² = (Δp·u)² + |Δp⊥ + θ u × r|²
  // ≤ (Δp·u)² + (|Δp⊥| + θ radius)², Δp⊥ = Δp − (Δp·u) u. No point travels farther.
  const Eigen::Vector3d dp = b.p - a.p;
  Eigen::Quaterniond d = b.q * a.q.conjugate();
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const double theta = sim::angleBetween(a.q, b.q), s = d.vec().norm();
  if (s < 1e-12) return dp.norm() + radius * theta;  // no rotation axis to speak of
  const Eigen::Vector3d u = d.vec() / s;
  const double along = dp.dot(u), across = (dp - along * u).norm() + radius * theta;
  return std::sqrt(along * along + across * across);
}

namespace {

int motionSteps(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution) {
  return std::max(1, static_cast<int>(std::ceil(ringSweep(a, b, world.ringRadius()) / resolution)));
}

// Checks the points of the ordered scan 1/n .. n/n; `lastValid` receives the largest t such that
// every point below it is valid.
bool checkOrdered(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution,
                  double* lastValid) {
  const int n = motionSteps(world, a, b, resolution);
  for (int i = 1; i <= n; ++i)
    if (!world.isValid(interpolate(a, b, static_cast<double>(i) / n))) {
      *lastValid = static_cast<double>(i - 1) / n;
      return false;
    }
  *lastValid = 1.0;
  return true;
}

}  // namespace

MotionCheck checkRingMotionInterior(const RingWorld& world, const sim::Pose& a, const sim::Pose& b,
                                    double resolution, int from, int to) {
  const int n = motionSteps(world, a, b, resolution);
  // Bisection order over the interior points i/n, 0 < i < n (a fixed order, so a check can stop
  // after `to` points and resume from there).
  std::vector<std::pair<int, int>> queue{{1, n - 1}};
  int index = 0;
  for (size_t k = 0; k < queue.size(); ++k) {
    const auto [lo, hi] = queue[k];
    if (lo > hi) continue;
    if (index >= to) return MotionCheck::Unfinished;
    const int mid = (lo + hi) / 2;
    if (index++ >= from && !world.isValid(interpolate(a, b, static_cast<double>(mid) / n))) return MotionCheck::Invalid;
    queue.emplace_back(lo, mid - 1);
    queue.emplace_back(mid + 1, hi);
  }
  return MotionCheck::Valid;
}

bool checkRingMotion(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution) {
  return world.isValid(b) && checkRingMotionInterior(world, a, b, resolution) == MotionCheck::Valid;
}

RingMotionValidator::RingMotionValidator(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const RingWorld> world, double resolution)
    : ob::MotionValidator(si), world_(std::move(world)), resolution_(resolution) {}

bool RingMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = checkRingMotion(*world_, stateToPose(s1), stateToPose(s2), resolution_);
  if (ok) ++valid_;
  else ++invalid_;
  return ok;
}

bool RingMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& lastValid) const {
  double t = 0;
  const sim::Pose a = stateToPose(s1), b = stateToPose(s2);
  const bool ok = checkOrdered(*world_, a, b, resolution_, &t);
  lastValid.second = t;
  if (lastValid.first) poseToState(interpolate(a, b, t), lastValid.first);
  if (ok) ++valid_;
  else ++invalid_;
  return ok;
}

ob::SpaceInformationPtr makeRingSpaceInformation(std::shared_ptr<const RingWorld> world,
                                                 const RingPlannerParams& params) {
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, params.boundLow[i]);
    bounds.setHigh(i, params.boundHigh[i]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([world](const ob::State* s) { return world->isValid(stateToPose(s)); });
  si->setMotionValidator(std::make_shared<RingMotionValidator>(si, world, params.resolution));
  si->setup();
  return si;
}

}  // namespace tangle::planner
