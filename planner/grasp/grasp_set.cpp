#include "planner/grasp/grasp_set.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "planner/robot/robot.hpp"

namespace tangle::planner {

namespace {

// The middle of the capsule whose ends bracket angle `a`, and its axis direction, turning with
// increasing angle. The middle, because the 20 mm pads then lie on one straight capsule (24 mm
// long here); across a joint the next capsule, turned 17 degrees, would dig ~3 mm into a pad.
struct TubePoint {
  Eigen::Vector3d point, along;
};
TubePoint tubeAt(const sim::RingGeometry& ring, double a) {
  const Eigen::Vector3d u(std::cos(a), std::sin(a), 0);
  for (const auto& [e0, e1] : ring.axes) {
    // The capsule spans angle a if its ends lie on either side of the radial line, in front.
    const double s0 = u.x() * e0.y() - u.y() * e0.x(), s1 = u.x() * e1.y() - u.y() * e1.x();
    if (s0 * s1 > 0 || u.dot(e0 + e1) <= 0) continue;
    Eigen::Vector3d along = (e1 - e0).normalized();
    if (u.cross(along).z() < 0) along = -along;
    return {0.5 * (e0 + e1), along};
  }
  throw std::logic_error("grasp angle " + std::to_string(a) + " rad lies in the ring's gap");
}

}  // namespace

std::vector<Grasp> makeGraspSet(const sim::RingGeometry& ring, GraspSet set) {
  std::vector<Grasp> out;
  const double squeeze = 0.001;  // close 1 mm past the tube so the pads press on it
  const double closed = Robot::fingerAngleForGap(2 * ring.tubeRadius - squeeze);
  for (int p = 0; p < 6; ++p) {
    // On the capsule chain itself, not on the circle its ends lie on: there the tube is up to
    // 0.9 mm further in and turned up to 8.7 degrees from the circle's tangent, enough for one
    // pad to miss it.
    const TubePoint tube = tubeAt(ring, kGraspAnglesDeg[p] * M_PI / 180.0);
    const double a = std::atan2(tube.point.y(), tube.point.x());
    const Eigen::Vector3d normal(0, 0, 1), tangent = tube.along;
    const Eigen::Vector3d radial = tangent.cross(normal);  // outward, perpendicular to the tube
    for (bool aligned : {false, true})
      for (bool flipped : {false, true}) {
        // Sideways: approach from outside the ring toward its centre. Aligned: approach along
        // -normal, from the ring's +z face. The tube is the tool z axis.
        Eigen::Vector3d x = aligned ? Eigen::Vector3d(-normal) : Eigen::Vector3d(-radial);
        Eigen::Vector3d z = tangent;
        if (flipped && aligned && set == GraspSet::Faces) x = -x;  // about the tube: the other face
        else if (flipped) z = -z;                                  // about the approach
        const Eigen::Vector3d y = z.cross(x);
        Eigen::Matrix3d R;
        R.col(0) = x;
        R.col(1) = y;
        R.col(2) = z;
        Grasp g;
        g.id = p * 4 + (aligned ? 2 : 0) + (flipped ? 1 : 0);
        g.position = p;
        g.angle = a;
        g.aligned = aligned;
        g.flipped = flipped;
        g.ringToTool.p = tube.point;
        g.ringToTool.q = Eigen::Quaterniond(R).normalized();
        g.closedFinger = closed;
        g.name = "p";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on chained operator+
        g.name += std::to_string(p);
        g.name += aligned ? "-aligned" : "-sideways";
        g.name += flipped ? "-flipped" : "-regular";
        out.push_back(g);
      }
  }
  return out;
}

}  // namespace tangle::planner
