#pragma once
// The collision checker's broad phase: which geom pairs MuJoCo's driver could ever hand to its
// narrow phase on a model (fixed at load), and the exact-conservative bounding-volume tests
// that prove a pair free before MuJoCo's narrow phase runs on it.
#include <mujoco/mujoco.h>

#include <vector>

namespace tangle::sim {

// Half-extents, in the geom's own frame and centred on it, of a box holding the geom: boxes and
// ellipsoids by their sizes, spheres, capsules and cylinders by radius and (half-)length, meshes
// by their bounding sphere about the geom frame. False for unbounded geoms (planes, hfields).
bool geomLocalExtents(const mjModel* m, int g, double e[3]);

// Are two oriented boxes separated along one of the three face axes of box A? Centres and
// row-major rotations as in mjData::geom_xpos / geom_xmat; t = centre of B - centre of A.
bool separatedOnAxesOf(const mjtNum* Ra, const double ea[3], const mjtNum* Rb, const double eb[3],
                       const double t[3]);

// The geom-pair rules of MuJoCo 2.2 that depend on the model alone. mj_contactFilter's:
// contype/conaffinity, same weld body (which includes static-static), parent-child (unless
// disabled); and <exclude> (a linear scan: test it last).
bool contactFilterRejects(const mjModel* m, int g1, int g2);
bool bodiesExcluded(const mjModel* m, int b1, int b2);
inline bool pairFilteredByModel(const mjModel* m, int g1, int g2) {
  return contactFilterRejects(m, g1, g2) || bodiesExcluded(m, m->geom_bodyid[g1], m->geom_bodyid[g2]);
}

// The contact margin MuJoCo uses for a dynamic geom pair (mj_assignMargin of the larger margin).
double pairMargin(const mjModel* m, int g1, int g2);

// World-frame axis-aligned box.
struct Aabb {
  double lo[3], hi[3];
};
// Provably apart: false for boxes that touch, overlap, or hold a NaN (a pose gone wrong is never
// declared free here; MuJoCo's narrow phase sees it).
inline bool apart(const Aabb& a, const Aabb& b) {
  return a.lo[0] > b.hi[0] || b.lo[0] > a.hi[0] || a.lo[1] > b.hi[1] || b.lo[1] > a.hi[1] || a.lo[2] > b.hi[2] ||
         b.lo[2] > a.hi[2];
}

struct GeomPair {
  int g1, g2;            // in the order mj_collideGeoms passes them on (by geom type)
  mjfCollision collide;  // MuJoCo's narrow-phase function for the two types
  double margin;         // the pair's contact margin
};

struct BodyPair {
  int b1, b2;      // b1 < b2
  int begin, end;  // its geom pairs: CandidatePairs::geomPairs[begin, end)
};

// Every geom pair that mj_collision (MuJoCo 2.2, dynamic pairs, no <pair> elements) could test
// on the model, grouped by body pair, in the order mj_collision visits them: body pairs by
// signature, then the first body's geoms, then the second's. A pair left out here is one
// MuJoCo's filter rejects whatever the state.
struct CandidatePairs {
  explicit CandidatePairs(const mjModel* m);
  std::vector<BodyPair> bodyPairs;
  std::vector<GeomPair> geomPairs;
};

}  // namespace tangle::sim
