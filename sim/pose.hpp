#pragma once
// Rigid poses, and the ONE place quaternion conventions are converted:
// MuJoCo and our files use (w, x, y, z); OMPL's SO3 state and Eigen's coeffs() use (x, y, z, w).
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string>

namespace tangle::sim {

struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();

  static Pose fromMujoco(const mjtNum* pos, const mjtNum* quatWxyz);
  void toMujoco(mjtNum* pos, mjtNum* quatWxyz) const;

  // [x, y, z, qw, qx, qy, qz]: the layout of every pose in our YAML/JSON files and plan.json.
  static Pose fromArray7(std::span<const double, 7> a);
  std::array<double, 7> toArray7() const;

  Pose operator*(const Pose& o) const { return {p + q * o.p, (q * o.q).normalized()}; }
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return p + q * x; }
  Pose inverse() const {
    const Eigen::Quaterniond qi = q.conjugate();
    return {-(qi * p), qi};
  }
};

// Parses a pose given as 7 numbers, rejecting NaN/inf and quaternions whose norm is off by more
// than 1e-3 (then normalised). Errors are InputError(where, field, reason).
Pose parsePose7(std::span<const double> values, const std::string& where, const std::string& field);

void quatMujocoToOmpl(const double wxyz[4], double xyzw[4]);
void quatOmplToMujoco(const double xyzw[4], double wxyz[4]);

// Rotation angle between two orientations, in [0, pi].
double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
// The rotation from `a` to `b` split about `axis` (in a's body frame): the angle between the
// axis as a and b carry it (tilt) and the turn about it that is left (twist), both in [0, pi].
// A ring's rest on a bar can differ in twist about its own axis where friction holds any.
struct TiltTwist {
  double tilt = 0, twist = 0;
};
TiltTwist tiltAndTwist(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, const Eigen::Vector3d& axis);

// Axis-angle rotation helper for readable test and scenario code.
Eigen::Quaterniond axisAngle(const Eigen::Vector3d& axis, double angle);

}  // namespace tangle::sim
