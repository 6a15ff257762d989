#include "planner/grasp/grasp_set.hpp"

#include <cmath>

#include "planner/arm/robot.hpp"

namespace tangle::planner {

std::vector<Grasp> makeGraspSet(const sim::RingGeometry& ring) {
  std::vector<Grasp> out;
  const double squeeze = 0.001;  // close 1 mm past the tube so the pads press on it
  const double closed = Robot::fingerAngleForGap(2 * ring.tubeRadius - squeeze);
  for (int p = 0; p < 6; ++p) {
    const double a = kGraspAnglesDeg[p] * M_PI / 180.0;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0), tangent(-std::sin(a), std::cos(a), 0),
        normal(0, 0, 1);
    for (bool aligned : {false, true})
      for (bool flipped : {false, true}) {
        // Sideways: approach from outside the ring toward its centre. Aligned: approach along
        // -normal (from the ring's +z side). The tube (tangent) is the tool z axis.
        const Eigen::Vector3d x = aligned ? Eigen::Vector3d(-normal) : Eigen::Vector3d(-radial);
        Eigen::Vector3d z = tangent;
        if (flipped) z = -z;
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
        g.ringToTool.p = ring.centreRadius * radial;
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
