#include "sim/pose.hpp"

#include <algorithm>
#include <cmath>

#include "sim/error.hpp"

namespace tangle::sim {

Pose Pose::fromMujoco(const mjtNum* pos, const mjtNum* quatWxyz) {
  return {Eigen::Vector3d(pos[0], pos[1], pos[2]),
          Eigen::Quaterniond(quatWxyz[0], quatWxyz[1], quatWxyz[2], quatWxyz[3]).normalized()};
}

void Pose::toMujoco(mjtNum* pos, mjtNum* quatWxyz) const {
  for (int i = 0; i < 3; ++i) pos[i] = p[i];
  quatWxyz[0] = q.w();
  quatWxyz[1] = q.x();
  quatWxyz[2] = q.y();
  quatWxyz[3] = q.z();
}

Pose Pose::fromArray7(std::span<const double, 7> a) {
  Eigen::Quaterniond q(a[3], a[4], a[5], a[6]);
  // Keep already-unit quaternions bit-exact, so files round-trip exactly.
  if (std::abs(q.squaredNorm() - 1.0) > 1e-12) q.normalize();
  return {Eigen::Vector3d(a[0], a[1], a[2]), q};
}

std::array<double, 7> Pose::toArray7() const {
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}

Pose parsePose7(std::span<const double> v, const std::string& where, const std::string& field) {
  if (v.size() != 7)
    throw InputError(where, field,
                     "a pose needs 7 numbers [x, y, z, qw, qx, qy, qz], got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(where, field, "pose has a NaN or infinite number");
  const double n = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
  if (std::abs(n - 1.0) > 1e-3)
    throw InputError(where, field, "quaternion is not unit (norm " + std::to_string(n) + ")");
  return Pose::fromArray7(std::span<const double, 7>(v.data(), 7));
}

void quatMujocoToOmpl(const double wxyz[4], double xyzw[4]) {
  xyzw[0] = wxyz[1];
  xyzw[1] = wxyz[2];
  xyzw[2] = wxyz[3];
  xyzw[3] = wxyz[0];
}

void quatOmplToMujoco(const double xyzw[4], double wxyz[4]) {
  wxyz[0] = xyzw[3];
  wxyz[1] = xyzw[0];
  wxyz[2] = xyzw[1];
  wxyz[3] = xyzw[2];
}

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(d);
}

TiltTwist tiltAndTwist(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d n = axis.normalized();
  const Eigen::Quaterniond rel = (a.normalized().inverse() * b.normalized()).normalized();  // in a's frame
  TiltTwist r;
  r.tilt = std::acos(std::clamp(n.dot(rel * n), -1.0, 1.0));
  // Swing-twist: the twist is rel's projection onto rotations about n.
  const double along = rel.vec().dot(n);
  r.twist = 2.0 * std::atan2(std::abs(along), std::abs(rel.w()));
  return r;
}

Eigen::Quaterniond axisAngle(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

}  // namespace tangle::sim
