#include "planner/object/chord_pose.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tangle::planner {

Eigen::Vector2d ChordPose::direction() const { return {std::cos(theta), std::sin(theta)}; }

sim::Pose liftChord(const ChordPose& c, const RingShape& ring, double normalOffset) {
  const Eigen::Vector3d d(std::cos(c.theta), std::sin(c.theta), 0), n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d gap = std::cos(c.spin) * d + std::sin(c.spin) * n;
  const Eigen::Vector3d axis = c.sign * d.cross(n);
  Eigen::Matrix3d m;
  m.col(0) = gap;
  m.col(1) = axis.cross(gap);
  m.col(2) = axis;
  // The ring's own gap direction (gapCentreAngle in its xy plane) goes onto `gap`.
  const Eigen::Matrix3d r = m * Eigen::AngleAxisd(-ring.gapCentreAngle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sim::Pose p;
  p.p = Eigen::Vector3d(c.centre.x(), c.centre.y(), normalOffset);
  p.q = Eigen::Quaterniond(r).normalized();
  return p;
}

std::optional<ChordPose> projectToChord(const sim::Pose& pose, const RingShape& ring) {
  const Eigen::Matrix3d r = pose.q.toRotationMatrix();
  const double radius = ring.centreRadius;
  // Circle points p + R (cos phi e1 + sin phi e2) with z = 0: A cos phi + B sin phi = -z / R.
  const double a = r(2, 0), b = r(2, 1), rho = std::hypot(a, b);
  if (rho < 1e-9) return std::nullopt;  // the ring lies in a plane parallel to the card
  const double k = -pose.p.z() / (radius * rho);
  if (std::abs(k) >= 1) return std::nullopt;
  const double phi0 = std::atan2(b, a), half = std::acos(k);
  auto at = [&](double phi) {
    const Eigen::Vector3d x = pose.p + radius * (std::cos(phi) * r.col(0) + std::sin(phi) * r.col(1));
    return Eigen::Vector2d(x.x(), x.y());
  };
  // P1: the crossing met first going along the ring from its gap (increasing ring angle).
  double phiA = phi0 - half, phiB = phi0 + half;
  auto after = [&](double phi) { return std::fmod(phi - ring.gapCentreAngle + 8 * M_PI, 2 * M_PI); };
  if (after(phiB) < after(phiA)) std::swap(phiA, phiB);
  const Eigen::Vector2d x1 = at(phiA), x2 = at(phiB);
  if ((x1 - x2).norm() < 1e-9) return std::nullopt;
  ChordPose c;
  c.centre = 0.5 * (x1 + x2);
  const Eigen::Vector2d d = (x1 - x2).normalized();
  c.theta = std::atan2(d.y(), d.x());
  const Eigen::Vector3d side = Eigen::Vector3d(d.x(), d.y(), 0).cross(Eigen::Vector3d::UnitZ());
  c.sign = r.col(2).dot(side) >= 0 ? 1 : -1;
  // In a lifted chord pose P1 sits at ring angle gapCentreAngle - sign * spin (chord_pose.hpp).
  c.spin = std::remainder(c.sign * (ring.gapCentreAngle - phiA), 2 * M_PI);
  return c;
}

ChordMode chordModeOfSpin(double spin) {
  const double s = std::remainder(spin, 2 * M_PI);
  if (s == 0) return ChordMode::GapAtP1;
  if (std::abs(std::abs(s) - M_PI) < 1e-12) return ChordMode::GapAtP2;
  return ChordMode::Hooked;
}

ChordVoids chordVoids(const CardLayout& layout, const Eigen::Vector2d& centre, double theta) {
  const Eigen::Vector2d d(std::cos(theta), std::sin(theta));
  const double radius = layout.ring().centreRadius;
  return {layout.clearVoid(centre + radius * d), layout.clearVoid(centre - radius * d)};
}

bool chordValid(const CardLayout& layout, const Eigen::Vector2d& centre, double theta, ChordMode mode) {
  const Eigen::Vector2d d(std::cos(theta), std::sin(theta));
  const double radius = layout.ring().centreRadius;
  auto clear = [&](const Eigen::Vector2d& p, bool gap) { return gap ? layout.gapCrossingClear(p) : layout.clearVoid(p) >= 0; };
  return clear(centre + radius * d, mode == ChordMode::GapAtP1) && clear(centre - radius * d, mode == ChordMode::GapAtP2);
}

bool chordMotionValid(const CardLayout& layout, const ChordPose& a, const ChordPose& b, ChordMode mode) {
  // Conservative advancement: no crossing moves more than travel * dt for a step dt, so a step
  // no longer than (the smaller crossing's margin) / travel cannot reach anything; at least one
  // check per 0.5 mm of crossing travel as well.
  const double dTheta = std::remainder(b.theta - a.theta, 2 * M_PI);
  const double radius = layout.ring().centreRadius;
  const double travel = (b.centre - a.centre).norm() + radius * std::abs(dTheta);
  if (travel <= 0) return chordValid(layout, a.centre, a.theta, mode);
  const double minStep = std::min(1.0, 0.0005 / travel);
  for (double t = 0;;) {
    const Eigen::Vector2d c = a.centre + t * (b.centre - a.centre);
    const double th = a.theta + t * dTheta;
    const Eigen::Vector2d d(std::cos(th), std::sin(th));
    const double margin = std::min(layout.crossingMargin(c + radius * d, mode == ChordMode::GapAtP1),
                                   layout.crossingMargin(c - radius * d, mode == ChordMode::GapAtP2));
    if (margin < 0) return false;
    if (t >= 1) return true;
    t = std::min(1.0, t + std::max(minStep, margin / travel));
  }
}
}  // namespace tangle::planner
