#include "sim/broadphase.hpp"

#include <algorithm>
#include <cmath>

namespace tangle::sim {

bool geomLocalExtents(const mjModel* m, int g, double e[3]) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      e[0] = s[0], e[1] = s[1], e[2] = s[2];
      return true;
    case mjGEOM_SPHERE:
      e[0] = e[1] = e[2] = s[0];
      return true;
    case mjGEOM_CAPSULE:
      e[0] = e[1] = s[0], e[2] = s[1] + s[0];
      return true;
    case mjGEOM_CYLINDER:
      e[0] = e[1] = s[0], e[2] = s[1];
      return true;
    case mjGEOM_PLANE:
    case mjGEOM_HFIELD:
      return false;
    default:
      if (m->geom_rbound[g] <= 0) return false;
      e[0] = e[1] = e[2] = m->geom_rbound[g];  // meshes: bounding sphere (centred on the geom frame)
      return true;
  }
}

bool separatedOnAxesOf(const mjtNum* Ra, const double ea[3], const mjtNum* Rb, const double eb[3],
                       const double t[3]) {
  for (int i = 0; i < 3; ++i) {
    // axis i of A = column i of the row-major xmat
    const double ax[3] = {Ra[i], Ra[3 + i], Ra[6 + i]};
    double proj = 0;
    for (int j = 0; j < 3; ++j) proj += eb[j] * std::abs(ax[0] * Rb[j] + ax[1] * Rb[3 + j] + ax[2] * Rb[6 + j]);
    if (std::abs(ax[0] * t[0] + ax[1] * t[1] + ax[2] * t[2]) > ea[i] + proj) return true;
  }
  return false;
}

bool bodiesExcluded(const mjModel* m, int b1, int b2) {
  const int s1 = ((b1 + 1) << 16) + b2 + 1, s2 = ((b2 + 1) << 16) + b1 + 1;
  for (int i = 0; i < m->nexclude; ++i)
    if (m->exclude_signature[i] == s1 || m->exclude_signature[i] == s2) return true;
  return false;
}

bool contactFilterRejects(const mjModel* m, int g1, int g2) {
  if (!((m->geom_contype[g1] & m->geom_conaffinity[g2]) || (m->geom_contype[g2] & m->geom_conaffinity[g1])))
    return true;
  const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
  const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
  if (w1 == w2) return true;
  if (!(m->opt.disableflags & mjDSBL_FILTERPARENT) && w1 && w2) {
    const int p1 = m->body_weldid[m->body_parentid[w1]], p2 = m->body_weldid[m->body_parentid[w2]];
    if (w1 == p2 || w2 == p1) return true;
  }
  return false;
}

double pairMargin(const mjModel* m, int g1, int g2) {
  if (m->opt.enableflags & mjENBL_OVERRIDE) return m->opt.o_margin;
  return std::max(m->geom_margin[g1], m->geom_margin[g2]);
}

CandidatePairs::CandidatePairs(const mjModel* m) {
  // mj_collision walks body pairs sorted by signature ((b1+1) << 16) + b2 + 1 with b1 < b2, and
  // within one the geoms of b1 in order, each against the geoms of b2 in order.
  for (int b1 = 0; b1 < m->nbody; ++b1)
    for (int b2 = b1 + 1; b2 < m->nbody; ++b2) {
      BodyPair bp{b1, b2, static_cast<int>(geomPairs.size()), 0};
      for (int i = 0; i < m->body_geomnum[b1]; ++i)
        for (int j = 0; j < m->body_geomnum[b2]; ++j) {
          int g1 = m->body_geomadr[b1] + i, g2 = m->body_geomadr[b2] + j;
          if (m->geom_type[g1] > m->geom_type[g2]) std::swap(g1, g2);  // as mj_collideGeoms does
          const mjfCollision f = mjCOLLISIONFUNC[m->geom_type[g1]][m->geom_type[g2]];
          if (!f || pairFilteredByModel(m, g1, g2)) continue;
          geomPairs.push_back({g1, g2, f, pairMargin(m, g1, g2)});
        }
      bp.end = static_cast<int>(geomPairs.size());
      if (bp.end > bp.begin) bodyPairs.push_back(bp);
    }
}

}  // namespace tangle::sim
