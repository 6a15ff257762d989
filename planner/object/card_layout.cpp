#include "planner/object/card_layout.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>

#include "sim/error.hpp"

namespace tangle::planner {

double RingShape::freeGap() const { return 2 * centreRadius * std::sin(gapHalfAngle) - 2 * tubeRadius; }

RingShape ringShape(const sim::RingGeometry& ring, const std::string& where) {
  RingShape s;
  s.centreRadius = ring.centreRadius;
  s.tubeRadius = ring.tubeRadius;
  s.boundRadius = ring.centreRadius + ring.tubeRadius;
  // Each capsule covers the shorter arc between its end points' angles; the gap is the longest
  // arc no capsule covers (found on a fine sampling, then snapped to the exact end angles).
  struct Arc {
    double from, length;
  };
  std::vector<Arc> arcs;
  std::vector<double> ends;
  double widest = 0;
  for (const auto& axis : ring.axes) {
    double a = std::atan2(axis[0].y(), axis[0].x()), b = std::atan2(axis[1].y(), axis[1].x());
    double len = std::remainder(b - a, 2 * M_PI);
    if (len < 0) {
      std::swap(a, b);
      len = -len;
    }
    arcs.push_back({a, len});
    ends.push_back(a);
    ends.push_back(b);
    widest = std::max(widest, len);
  }
  constexpr int kSamples = 36000;
  std::vector<char> covered(kSamples, 0);
  for (const Arc& arc : arcs) {
    const int n = static_cast<int>(std::ceil(arc.length / (2 * M_PI) * kSamples)) + 1;
    for (int k = 0; k <= n; ++k) {
      const double th = arc.from + arc.length * k / n;
      const int i = static_cast<int>(std::floor(std::fmod(th + 4 * M_PI, 2 * M_PI) / (2 * M_PI) * kSamples)) % kSamples;
      covered[i] = 1;
    }
  }
  int bestStart = -1, bestLen = 0;
  for (int i = 0; i < kSamples; ++i) {
    if (covered[i] || !covered[(i + kSamples - 1) % kSamples]) continue;  // start of an uncovered run
    int len = 0;
    while (len < kSamples && !covered[(i + len) % kSamples]) ++len;
    if (len > bestLen) bestLen = len, bestStart = i;
  }
  if (bestStart < 0 || bestLen < 2) throw InputError(where, "ring geoms", "the capsules leave no gap in the ring");
  auto snap = [&](double th) {  // the capsule end angle nearest to th
    double best = th, dist = 1e9;
    for (double e : ends)
      if (const double d = std::abs(std::remainder(e - th, 2 * M_PI)); d < dist) dist = d, best = e;
    return best;
  };
  const double from = snap(2 * M_PI * bestStart / kSamples);
  const double to = snap(2 * M_PI * (bestStart + bestLen) / kSamples);
  const double gap = std::fmod(to - from + 4 * M_PI, 2 * M_PI);
  s.gapHalfAngle = gap / 2;
  s.gapCentreAngle = std::remainder(from + gap / 2, 2 * M_PI);
  s.sagitta = ring.centreRadius * (1 - std::cos(widest / 2));
  return s;
}

CardLayout::CardLayout(const RingWorld& world) : clearance_(world.clearance()) {
  ring_ = ringShape(world.puzzle().ring, "object model");
  readMaterial(world);
  crossingRadius_ = ring_.tubeRadius + clearance_ + ring_.sagitta + kCrossingBand;
  labelVoids(world);
  readBlockers(world);
}

void CardLayout::readMaterial(const RingWorld& world) {
  const mjModel* m = world.model();
  const int card = world.puzzle().cardBody;
  lo_ = Eigen::Vector2d::Constant(1e9);
  hi_ = Eigen::Vector2d::Constant(-1e9);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != card || (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)) continue;
    const char* nm = mj_id2name(m, mjOBJ_GEOM, g);
    std::string name = std::to_string(g);
    if (nm) name = nm;
    const std::string field = "card geom '" + name + "'";
    if (m->geom_type[g] != mjGEOM_BOX) throw InputError("object model", field, "must be a box (the card plane is read from boxes)");
    const sim::Pose local = sim::Pose::fromMujoco(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    const Eigen::Matrix3d r = local.q.toRotationMatrix();
    int normal = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(std::abs(r(2, k)) - 1) < 1e-6) normal = k;
    if (normal < 0) throw InputError("object model", field, "must have one axis along the card normal");
    const double* size = m->geom_size + 3 * g;
    const double top = std::abs(local.p.z()) + size[normal];
    if (std::abs(local.p.z()) > 1e-6) throw InputError("object model", field, "must be centred in the card plane (z = 0)");
    halfThickness_ = std::max(halfThickness_, top);
    Box2 b;
    b.name = name;
    b.centre = local.p.head<2>();
    const int u = (normal + 1) % 3, v = (normal + 2) % 3;
    // The in-plane axes: u's direction in the card plane gives the angle; v is perpendicular.
    b.angle = std::atan2(r(1, u), r(0, u));
    b.half = Eigen::Vector2d(size[u], size[v]);
    const Eigen::Rotation2Dd rot(b.angle);
    for (int cx = -1; cx <= 1; cx += 2)
      for (int cy = -1; cy <= 1; cy += 2) {
        const Eigen::Vector2d corner = b.centre + rot * Eigen::Vector2d(cx * b.half.x(), cy * b.half.y());
        lo_ = lo_.cwiseMin(corner);
        hi_ = hi_.cwiseMax(corner);
      }
    material_.push_back(b);
  }
  if (material_.empty()) throw InputError("object model", "body 'card'", "has no collision geoms");
}

void CardLayout::readBlockers(const RingWorld& world) {
  const mjModel* m = world.model();
  const sim::Puzzle& puzzle = world.puzzle();
  const sim::Pose toCard = puzzle.cardPose(m).inverse();
  const double radius = ring_.centreRadius, reach = ring_.tubeRadius + clearance_;
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (body == puzzle.cardBody || body == puzzle.ringBody) continue;
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    if (body != 0 && (m->body_weldid[body] != 0 || m->body_mocapid[body] >= 0)) continue;  // moving: not ours
    const double* s = m->geom_size + 3 * g;
    Eigen::Vector3d half;
    switch (m->geom_type[g]) {
      case mjGEOM_BOX: half = Eigen::Vector3d(s[0], s[1], s[2]); break;
      case mjGEOM_ELLIPSOID: half = Eigen::Vector3d(s[0], s[1], s[2]); break;
      case mjGEOM_SPHERE: half = Eigen::Vector3d::Constant(s[0]); break;
      case mjGEOM_CAPSULE: half = Eigen::Vector3d(s[0], s[0], s[1] + s[0]); break;
      case mjGEOM_CYLINDER: half = Eigen::Vector3d(s[0], s[0], s[1]); break;
      case mjGEOM_PLANE: continue;  // a floor far below: MuJoCo's check covers it
      default: half = Eigen::Vector3d::Constant(m->geom_rbound[g]); break;
    }
    sim::Pose pose = sim::Pose::fromMujoco(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    for (int b = body; b != 0; b = m->body_parentid[b]) pose = sim::Pose::fromMujoco(m->body_pos + 3 * b, m->body_quat + 4 * b) * pose;
    pose = toCard * pose;
    // Its box in the card frame (axis-aligned, around the geom's box).
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c(corner & 1 ? half.x() : -half.x(), corner & 2 ? half.y() : -half.y(), corner & 4 ? half.z() : -half.z());
      lo = lo.cwiseMin(pose * c);
      hi = hi.cwiseMax(pose * c);
    }
    if (lo.z() > reach || hi.z() < -reach) continue;  // clear of every crossing's tube
    // The tube near a crossing bends toward the ring's centre by R - sqrt(R^2 - z^2) at height z.
    const double zMax = std::min(radius, std::max(std::abs(lo.z()), std::abs(hi.z())) + reach);
    Blocker bl;
    bl.box.name = mj_id2name(m, mjOBJ_GEOM, g) ? mj_id2name(m, mjOBJ_GEOM, g) : std::to_string(g);
    bl.box.centre = 0.5 * (lo + hi).head<2>();
    bl.box.half = 0.5 * (hi - lo).head<2>();
    bl.clearance = crossingRadius_ + radius - std::sqrt(radius * radius - zMax * zMax);
    blockers_.push_back(bl);
  }
}

bool CardLayout::gapCrossingClear(const Eigen::Vector2d& p) const { return crossingMargin(p, true) >= 0; }

double CardLayout::crossingMargin(const Eigen::Vector2d& p, bool gap) const {
  double m = gap ? 1e9 : materialDistance(p) - crossingRadius_;
  for (const Blocker& b : blockers_)
    m = std::min(m, ((p - b.box.centre).cwiseAbs() - b.box.half).cwiseMax(0.0).norm() - b.clearance);
  return m;
}

double CardLayout::materialDistance(const Eigen::Vector2d& p) const {
  double best = 1e9;
  for (const Box2& b : material_) {
    const Eigen::Vector2d local = Eigen::Rotation2Dd(-b.angle) * (p - b.centre);
    best = std::min(best, (local.cwiseAbs() - b.half).cwiseMax(0.0).norm());
  }
  return best;
}

void CardLayout::labelVoids(const RingWorld& world) {
  const double margin = 4 * kGridCell;
  gridOrigin_ = lo_ - Eigen::Vector2d::Constant(margin);
  const Eigen::Vector2d span = hi_ - lo_ + Eigen::Vector2d::Constant(2 * margin);
  nx_ = static_cast<int>(std::ceil(span.x() / kGridCell));
  ny_ = static_cast<int>(std::ceil(span.y() / kGridCell));
  labels_.assign(static_cast<size_t>(nx_) * ny_, -2);  // -2 free, not yet labelled
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const Eigen::Vector2d c = gridOrigin_ + kGridCell * Eigen::Vector2d(ix + 0.5, iy + 0.5);
      if (materialDistance(c) <= 0) labels_[static_cast<size_t>(iy) * nx_ + ix] = -1;
    }
  // Flood fill (4-connected); the region touching the grid's border is the outside (void 0).
  auto fill = [&](int sx, int sy, int label) {
    std::deque<std::pair<int, int>> queue{{sx, sy}};
    labels_[static_cast<size_t>(sy) * nx_ + sx] = label;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
    while (!queue.empty()) {
      const auto [x, y] = queue.front();
      queue.pop_front();
      const Eigen::Vector2d c = gridOrigin_ + kGridCell * Eigen::Vector2d(x + 0.5, y + 0.5);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
      const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= nx_ || n[1] >= ny_) continue;
        int& l = labels_[static_cast<size_t>(n[1]) * nx_ + n[0]];
        if (l != -2) continue;
        l = label;
        queue.emplace_back(n[0], n[1]);
      }
    }
    const Eigen::Vector2d pad = Eigen::Vector2d::Constant(kGridCell / 2);
    return std::pair{Eigen::Vector2d(lo - pad), Eigen::Vector2d(hi + pad)};
  };
  fill(0, 0, 0);
  voids_.push_back({"outside", -1, lo_, hi_});
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix)
      if (labels_[static_cast<size_t>(iy) * nx_ + ix] == -2) {
        const int label = static_cast<int>(voids_.size());
        const auto [lo, hi] = fill(ix, iy, label);
        voids_.push_back({"void" + std::to_string(label), -1, lo, hi});
      }
  // Name the holes by the sites in them (the linking numbers are counted on those sites).
  const mjModel* m = world.model();
  for (int i = 0; i < 2; ++i) {
    const int site = world.puzzle().holeSite[i];
    const Eigen::Vector2d c(m->site_pos[3 * site], m->site_pos[3 * site + 1]);
    const int v = voidAt(c);
    const std::string name = mj_id2name(m, mjOBJ_SITE, site);
    if (v <= 0) throw InputError("object model", "site '" + name + "'", "is not inside a hole of the card");
    voids_[v].name = name;
    voids_[v].holeSite = i;
  }
}

int CardLayout::cellVoid(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return 0;
  return labels_[static_cast<size_t>(iy) * nx_ + ix];
}

int CardLayout::voidAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d g = (p - gridOrigin_) / kGridCell;
  const int ix = static_cast<int>(std::floor(g.x())), iy = static_cast<int>(std::floor(g.y()));
  if (const int l = cellVoid(ix, iy); l >= 0) return l;
  if (materialDistance(p) <= 0) return -1;
  for (int dy = -1; dy <= 1; ++dy)  // a free point in a cell whose centre is material
    for (int dx = -1; dx <= 1; ++dx)
      if (const int l = cellVoid(ix + dx, iy + dy); l >= 0) return l;
  return -1;
}

int CardLayout::clearVoid(const Eigen::Vector2d& p) const {
  return materialDistance(p) < crossingRadius_ || !gapCrossingClear(p) ? -1 : voidAt(p);
}

bool CardLayout::segmentHitsMaterial(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double pad) const {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.0005)));
  for (int k = 0; k <= n; ++k)
    if (materialDistance(a + (b - a) * (static_cast<double>(k) / n)) < pad) return true;
  return false;
}

}  // namespace tangle::planner
