#include "planner/object/ring_space.hpp"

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

namespace {

// Checks the interior points i/n (0 < i < n) in bisection order; `lastValid` (if given) receives
// the largest t such that every checked point below it is valid.
bool checkSegments(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution,
                   double* lastValid) {
  const int n = std::max(1, static_cast<int>(std::ceil(ringTravel(a, b, world.ringRadius()) / resolution)));
  if (lastValid) {
    // Ordered scan so the first invalid point is known exactly.
    for (int i = 1; i <= n; ++i)
      if (!world.isValid(interpolate(a, b, static_cast<double>(i) / n))) {
        *lastValid = static_cast<double>(i - 1) / n;
        return false;
      }
    *lastValid = 1.0;
    return true;
  }
  if (!world.isValid(b)) return false;
  // Bisection order over the interior points.
  std::vector<std::pair<int, int>> queue{{1, n - 1}};
  for (size_t k = 0; k < queue.size(); ++k) {
    const auto [lo, hi] = queue[k];
    if (lo > hi) continue;
    const int mid = (lo + hi) / 2;
    if (!world.isValid(interpolate(a, b, static_cast<double>(mid) / n))) return false;
    queue.emplace_back(lo, mid - 1);
    queue.emplace_back(mid + 1, hi);
  }
  return true;
}

}  // namespace

bool checkRingMotion(const RingWorld& world, const sim::Pose& a, const sim::Pose& b, double resolution) {
  return checkSegments(world, a, b, resolution, nullptr);
}

RingMotionValidator::RingMotionValidator(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const RingWorld> world, double resolution)
    : ob::MotionValidator(si), world_(std::move(world)), resolution_(resolution) {}

bool RingMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = checkSegments(*world_, stateToPose(s1), stateToPose(s2), resolution_, nullptr);
  if (ok) ++valid_;
  else ++invalid_;
  return ok;
}

bool RingMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& lastValid) const {
  double t = 0;
  const sim::Pose a = stateToPose(s1), b = stateToPose(s2);
  const bool ok = checkSegments(*world_, a, b, resolution_, &t);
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
