#pragma once
// The puzzle's topology: how the ring's closed centre line links each hole of the card.
#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "sim/pose.hpp"

namespace tangle::sim {

// The ring as the model builds it: a chain of capsules on a circle in the body's xy plane.
struct RingGeometry {
  double centreRadius = 0;  // radius of the circle the capsule ends lie on (m)
  double tubeRadius = 0;    // capsule radius (m)
  int segments = 0;
  // Each capsule's axis (its two end points, ring frame): the tube's real centre line, a polygon
  // inscribed in the circle (up to R (1 - cos(half a segment's angle)) inside it).
  std::vector<std::array<Eigen::Vector3d, 2>> axes;
};

// Reads the capsules of body `ring` (their end points lie on the centre circle). Throws
// InputError(where, ...) if the body has no capsules or they are not on one circle.
RingGeometry ringGeometry(const mjModel* m, int ringBody, const std::string& where);

// A hole as a rectangle: pose of its box site (z = card normal) and its in-plane half-sizes.
struct HoleRect {
  Pose pose;
  double halfX = 0, halfY = 0;
};

// Reads site `siteId` from a model whose kinematics have been computed in `d`.
HoleRect holeRect(const mjModel* m, const mjData* d, int siteId);

// Signed number of crossings of the ring's closed centre line (closed across the gap) through
// the hole's rectangle; +1 when the line, followed counter-clockwise about the ring's z axis,
// crosses along the hole's +z. Integer-valued for any pose where the crossings miss the rim.
int linkingNumber(const Pose& ringWorld, double centreRadius, const HoleRect& hole,
                  int samples = 1440);

}  // namespace tangle::sim
