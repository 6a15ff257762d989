#pragma once
// The puzzle seen in the card plane, derived from the compiled model alone: the card's material
// (its box geoms), its voids (the holes and the outside) and the ring's dimensions (radius, tube,
// gap). Nothing about the shipped geometry is assumed; docs/ring-planner.md ("Doors from the
// geometry") explains how level 1 uses it.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "planner/object/ring_world.hpp"

namespace tangle::planner {

// The ring as its capsules build it (ring frame: z normal to the ring plane).
struct RingShape {
  double centreRadius = 0;    // circle through the capsule ends (m)
  double tubeRadius = 0;      // capsule radius (m)
  double boundRadius = 0;     // centre line + tube: every ring point is within it of the centre
  double gapHalfAngle = 0;    // half the missing arc between the two end-cap centres (rad)
  double gapCentreAngle = 0;  // direction of the gap's middle in the ring's xy plane (rad; 0 = +x)
  double sagitta = 0;         // how far inside the circle a capsule's axis can be (m)
  // Free distance between the end caps along the gap's chord (m).
  double freeGap() const;
};

// Reads the ring's capsules: the gap is the largest arc no capsule covers. Throws
// InputError(where, "ring geoms", ...) when the capsules leave no gap.
RingShape ringShape(const sim::RingGeometry& ring, const std::string& where);

class CardLayout {
 public:
  // A material box of the card, in the card plane (its own axes rotated by `angle` about the
  // card normal).
  struct Box2 {
    std::string name;
    Eigen::Vector2d centre, half;
    double angle = 0;
  };
  // A connected free region of the card plane. Void 0 is the outside; the others are holes.
  struct Void {
    std::string name;        // the hole site it holds ("hole_a", "hole_b"), or "outside", "void<k>"
    int holeSite = -1;       // 0 = hole_a, 1 = hole_b (the linking numbers' order); -1 none
    Eigen::Vector2d lo, hi;  // bounding box (the outside: the card's)
  };

  // The card body's collision geoms must be boxes with one axis along the card normal, and
  // flat (centred in the card plane); anything else is InputError(where, "card geom '<name>'").
  explicit CardLayout(const RingWorld& world);

  const std::vector<Box2>& material() const { return material_; }
  // Everything else in the world that meets the card plane (the stand, obstacles): boxes around
  // it in the plane, each with the clearance a crossing needs from it (no gap passes these).
  struct Blocker {
    Box2 box;
    double clearance = 0;
  };
  const std::vector<Blocker>& blockers() const { return blockers_; }
  double halfThickness() const { return halfThickness_; }
  const RingShape& ring() const { return ring_; }
  double clearance() const { return clearance_; }
  const Eigen::Vector2d& lo() const { return lo_; }  // bounding box of the material
  const Eigen::Vector2d& hi() const { return hi_; }
  int voidCount() const { return static_cast<int>(voids_.size()); }
  const Void& voidInfo(int v) const { return voids_[v]; }

  // Distance from p to the card's material (0 inside it).
  double materialDistance(const Eigen::Vector2d& p) const;
  // The void p lies in; -1 when p is in (or within one grid cell of) the material.
  int voidAt(const Eigen::Vector2d& p) const;
  // The void holding a disc of radius crossingRadius() about p, or -1 if the disc meets material
  // or p is too near a blocker.
  int clearVoid(const Eigen::Vector2d& p) const;
  // Where the gap may cross the plane: anywhere clear of the blockers (the card fits the gap).
  bool gapCrossingClear(const Eigen::Vector2d& p) const;
  // How far a crossing at p may move before it could touch what it must keep clear of (the
  // material and the blockers; only the blockers for the gap's crossing); negative: already does.
  double crossingMargin(const Eigen::Vector2d& p, bool gap) const;
  // Clearance a tube crossing the card plane needs from the material in that plane: tube radius
  // + planning clearance + the capsule chain's sagitta + a small band (kCrossingBand).
  double crossingRadius() const { return crossingRadius_; }
  // True when the straight segment a-b meets the material (sampled at 0.5 mm).
  bool segmentHitsMaterial(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double pad) const;

  // Band added to a crossing's clearance in the plane, for what the disc model leaves out (the
  // tube's slight tilt within the card's thickness) (m).
  static constexpr double kCrossingBand = 0.0005;
  // Grid cell of the void labelling (m); a void narrower than this is not found.
  static constexpr double kGridCell = 0.001;

 private:
  void readMaterial(const RingWorld& world);
  void readBlockers(const RingWorld& world);
  void labelVoids(const RingWorld& world);
  int cellVoid(int ix, int iy) const;

  std::vector<Box2> material_;
  std::vector<Blocker> blockers_;
  std::vector<Void> voids_;
  RingShape ring_;
  double halfThickness_ = 0, clearance_ = 0, crossingRadius_ = 0;
  Eigen::Vector2d lo_, hi_;
  // Void labels on a grid over the material's box (plus a margin): -1 material.
  Eigen::Vector2d gridOrigin_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> labels_;
};

}  // namespace tangle::planner
