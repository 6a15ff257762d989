#include "sim/topology.hpp"

#include <cmath>

#include "sim/error.hpp"

namespace tangle::sim {

RingGeometry ringGeometry(const mjModel* m, int ringBody, const std::string& where) {
  RingGeometry g;
  double rMin = 1e9, rMax = 0;
  for (int i = 0; i < m->ngeom; ++i) {
    if (m->geom_bodyid[i] != ringBody || m->geom_type[i] != mjGEOM_CAPSULE) continue;
    const Pose local = Pose::fromMujoco(m->geom_pos + 3 * i, m->geom_quat + 4 * i);
    const Eigen::Vector3d half = local.q * Eigen::Vector3d(0, 0, m->geom_size[3 * i + 1]);
    g.axes.push_back({Eigen::Vector3d(local.p - half), Eigen::Vector3d(local.p + half)});
    for (const Eigen::Vector3d& end : {Eigen::Vector3d(local.p + half), Eigen::Vector3d(local.p - half)}) {
      if (std::abs(end.z()) > 1e-6)
        throw InputError(where, "ring geoms", "capsule end off the ring's xy plane");
      rMin = std::min(rMin, end.norm());
      rMax = std::max(rMax, end.norm());
    }
    g.tubeRadius = m->geom_size[3 * i];
    ++g.segments;
  }
  if (g.segments == 0) throw InputError(where, "body 'ring'", "has no capsule geoms");
  if (rMax - rMin > 1e-6) throw InputError(where, "ring geoms", "capsule ends are not on one circle");
  g.centreRadius = 0.5 * (rMin + rMax);
  return g;
}

HoleRect holeRect(const mjModel* m, const mjData* d, int siteId) {
  HoleRect h;
  h.pose.p = Eigen::Vector3d(d->site_xpos[3 * siteId], d->site_xpos[3 * siteId + 1],
                             d->site_xpos[3 * siteId + 2]);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->site_xmat[9 * siteId + 3 * r + c];
  h.pose.q = Eigen::Quaterniond(R).normalized();
  h.halfX = m->site_size[3 * siteId];
  h.halfY = m->site_size[3 * siteId + 1];
  return h;
}

int linkingNumber(const Pose& ringWorld, double centreRadius, const HoleRect& hole, int samples) {
  const Pose toHole = hole.pose.inverse() * ringWorld;
  auto point = [&](int k) {
    const double th = 2.0 * M_PI * k / samples;
    return toHole * Eigen::Vector3d(centreRadius * std::cos(th), centreRadius * std::sin(th), 0);
  };
  int link = 0;
  Eigen::Vector3d a = point(0);
  for (int k = 1; k <= samples; ++k) {
    const Eigen::Vector3d b = point(k % samples);
    if ((a.z() < 0) != (b.z() < 0)) {
      const double t = a.z() / (a.z() - b.z());
      const Eigen::Vector3d x = a + t * (b - a);
      if (std::abs(x.x()) <= hole.halfX && std::abs(x.y()) <= hole.halfY) link += b.z() > a.z() ? 1 : -1;
    }
    a = b;
  }
  return link;
}

}  // namespace tangle::sim
