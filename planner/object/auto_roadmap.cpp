#include "planner/object/auto_roadmap.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "planner/object/hook_sampler.hpp"

namespace tangle::planner {

namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;

namespace {

// The canonical doors (AutoBuilder::findDoor): search step of P1 along a slide (m), how far P1
// goes on once it is clear of the bar (m), and the plane poses' spacing along a swing (rad).
constexpr double kDoorStep = 0.001;
constexpr double kDoorBeyond = 0.003;
constexpr double kDoorSwingStep = 5 * M_PI / 180;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Layers of a chord pose: 0 = the gap away from the card (any spin; needs both crossings clear),
// 1 = the gap at P1, 2 = the gap at P2. A hooked chord pose is in all three, joined by spinning.
constexpr ChordMode kLayerMode[3] = {ChordMode::Hooked, ChordMode::GapAtP1, ChordMode::GapAtP2};

struct PlaneNode {
  ChordPose q;
  bool in[3] = {false, false, false};
};
struct PlaneEdge {
  int a, b;
  int layer;  // 0: valid with any spin; 1, 2: only with the gap at P1 / P2
};

// The visibility roadmap of chord poses in the card plane (Siméon, Laumond, Nissoux's rule on
// the three layers): cheap exact plane checks, a few hundred poses in the end.
class PlaneRoadmap {
 public:
  PlaneRoadmap(const CardLayout& layout, const AutoRoadmapOptions& o) : layout_(layout), o_(o) {}

  // Returns the kept pose's index, or -1.
  int add(const ChordPose& q, bool forced) {
    PlaneNode n{q, {}};
    for (int l = 0; l < 3; ++l) n.in[l] = chordValid(layout_, q.centre, q.theta, kLayerMode[l]);
    if (!n.in[0] && !n.in[1] && !n.in[2]) return -1;
    for (const PlaneNode& m : nodes_)
      if (distance(q, m.q) < 1e-12) return -1;  // already there (e.g. a door's first pose)
    // Plane edges to what this pose sees, per layer (a hooked edge serves all three layers).
    std::vector<PlaneEdge> seen;
    std::set<int> hookedSeen;
    for (int l = 0; l < 3; ++l) {
      if (!n.in[l]) continue;
      for (int v : nearest(q, l)) {
        if (l > 0 && hookedSeen.count(v)) continue;
        if (chordMotionValid(layout_, q, nodes_[v].q, kLayerMode[l])) {
          seen.push_back({-1, v, l});
          if (l == 0) hookedSeen.insert(v);
        }
      }
    }
    std::map<int, int> components;  // component root -> first (nearest) edge into it
    for (size_t i = 0; i < seen.size(); ++i) components.emplace(uf_.find(3 * seen[i].b + seen[i].layer), static_cast<int>(i));
    if (!forced && components.size() == 1) return -1;  // adds nothing a kept pose does not give
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(n);
    for (int l = 0; l < 3; ++l) uf_.add();
    if (n.in[0]) uf_.unite(3 * id, 3 * id + 1), uf_.unite(3 * id, 3 * id + 2);
    std::vector<int> keep;
    if (forced) {
      for (size_t i = 0; i < seen.size(); ++i) keep.push_back(static_cast<int>(i));
    } else {
      for (auto [root, i] : components) keep.push_back(i);
    }
    for (int i : keep) {
      PlaneEdge e = seen[i];
      e.a = id;
      edges_.push_back(e);
      for (int l = 0; l < 3; ++l)
        if (e.layer == 0 ? nodes_[e.b].in[l] && n.in[l] : l == e.layer) uf_.unite(3 * id + l, 3 * e.b + l);
    }
    return id;
  }

  const std::vector<PlaneNode>& nodes() const { return nodes_; }
  int component(int node, int layer) const { return uf_.find(3 * node + layer); }
  const std::vector<PlaneEdge>& edges() const { return edges_; }

 private:
  double distance(const ChordPose& a, const ChordPose& b) const {
    return (a.centre - b.centre).norm() + layout_.ring().centreRadius * std::abs(std::remainder(a.theta - b.theta, 2 * M_PI));
  }
  std::vector<int> nearest(const ChordPose& q, int layer) const {
    std::vector<std::pair<double, int>> d;
    for (int v = 0; v < static_cast<int>(nodes_.size()); ++v)
      if (nodes_[v].in[layer])
        if (const double x = distance(q, nodes_[v].q); x <= o_.maxPlaneEdge) d.emplace_back(x, v);
    const size_t k = std::min<size_t>(d.size(), static_cast<size_t>(o_.planeNeighbours));
    std::partial_sort(d.begin(), d.begin() + static_cast<long>(k), d.end());
    std::vector<int> out;
    for (size_t i = 0; i < k; ++i) out.push_back(d[i].second);
    return out;
  }

  const CardLayout& layout_;
  const AutoRoadmapOptions& o_;
  std::vector<PlaneNode> nodes_;
  std::vector<PlaneEdge> edges_;
  UnionFind uf_;  // over (node, layer)
};

// Everything the build accumulates before it becomes a Roadmap.
struct Build {
  std::vector<sim::Pose> poses;
  std::vector<std::pair<int, int>> edges;
};

class AutoBuilder {
 public:
  AutoBuilder(std::shared_ptr<const RingWorld> world, const RingPlannerParams& params, const AutoRoadmapOptions& o,
              const ob::PlannerTerminationCondition& ptc, AutoRoadmapReport& rep)
      : world_(std::move(world)), sampler_(world_), layout_(sampler_.layout()), params_(params), o_(o), ptc_(ptc),
        rep_(rep), rng_(o.seed) {}

  void run(Roadmap& out) {
    auto stage = [&](const char* name, auto&& f) {
      const auto t0 = Clock::now();
      f();
      rep_.stages.emplace_back(name, since(t0));
    };
    for (const HookSite& s : sampler_.sites()) rep_.sites.push_back(s.name);
    PlaneRoadmap plane(layout_, o_);
    stage("plane roadmap", [&] { buildPlane(plane); });
    Build b;
    stage("lift and check", [&] { lift(plane, b); });
    stage("exits", [&] { addExits(plane, b); });
    for (const sim::Pose& p : b.poses) out.addVertex(p);
    for (auto [u, v] : b.edges) out.addEdge(u, v);
    auto roadmap = std::shared_ptr<Roadmap>(&out, [](Roadmap*) {});  // the planner works on `out`
    RingPlanner planner(world_, roadmap, params_, rng_());
    out.geometry = planner.validationKey();
    stage("free space", [&] { addFree(planner); });
    stage("grow roadmap", [&] { connect(planner, out); });
    stage("keep one component", [&] { keepLargest(out); });
  }

 private:
  void buildPlane(PlaneRoadmap& plane) {
    addDoors(plane);
    // Coverage: chord poses at every hook site, kept whatever they see.
    for (const HookSite& site : sampler_.sites())
      for (int k = 0; k < o_.siteCoverage; ++k) {
        std::optional<ChordPose> c = k == 0 ? std::optional<ChordPose>(site.representative) : drawAt(site);
        if (c) plane.add(*c, true);

      }
    // Exits: both crossings outside, close to the card, nothing between them.
    {
      const double rho = layout_.crossingRadius(), radius = layout_.ring().centreRadius;
      const Eigen::Vector2d lo = layout_.lo() - Eigen::Vector2d::Constant(rho + 0.03);
      const Eigen::Vector2d hi = layout_.hi() + Eigen::Vector2d::Constant(rho + 0.03);
      std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), angle(-M_PI, M_PI);
      for (int kept = 0, tries = 0; kept < o_.exitCoverage && tries < 200 * o_.exitCoverage; ++tries) {
        ChordPose q;
        const Eigen::Vector2d p1(ux(rng_), uy(rng_));
        q.theta = angle(rng_);
        q.centre = p1 - radius * q.direction();
        if (layout_.clearVoid(p1) != 0 || layout_.materialDistance(p1) > rho + 0.03 || !canExit(q)) continue;
        kept += plane.add(q, true) >= 0;
      }
    }
    // Then the visibility rule: half with P1 in a hole (where the narrow cells are), half with
    // P1 anywhere over the card (and a crossing's width beyond it).
    const double rho = layout_.crossingRadius(), radius = layout_.ring().centreRadius;
    const Eigen::Vector2d lo = layout_.lo() - Eigen::Vector2d::Constant(rho + 0.02);
    const Eigen::Vector2d hi = layout_.hi() + Eigen::Vector2d::Constant(rho + 0.02);
    std::uniform_real_distribution<double> unit(0, 1), angle(-M_PI, M_PI);
    for (int i = 0; i < o_.planeSamples && !ptc_; ++i) {
      Eigen::Vector2d from = lo, to = hi;
      if (i % 2 == 0 && layout_.voidCount() > 1) {
        const int hole = 1 + static_cast<int>(unit(rng_) * (layout_.voidCount() - 1)) % (layout_.voidCount() - 1);
        from = layout_.voidInfo(hole).lo;
        to = layout_.voidInfo(hole).hi;
      }
      const Eigen::Vector2d p1(from.x() + unit(rng_) * (to.x() - from.x()), from.y() + unit(rng_) * (to.y() - from.y()));
      ChordPose q;
      q.theta = angle(rng_);
      q.centre = p1 - radius * q.direction();
      plane.add(q, false);
      ++rep_.planeSamples;
    }
    rep_.planeNodes = static_cast<int>(plane.nodes().size());
    rep_.planeEdges = static_cast<int>(plane.edges().size());
  }

  // The canonical doors of every site, kept in order (a human's key poses, found by the plane):
  // from the site's representative chord pose with the gap at P1, P1 leaves its hole across the
  // nearest bar — by sliding the whole chord along an axis or away from P2, or by swinging about
  // P2 (which must stay in its hole) — whichever moves P1 least. For a site between two holes
  // the door of either crossing.
  void addDoors(PlaneRoadmap& plane) {
    for (const HookSite& site : sampler_.sites()) {
      std::vector<ChordPose> from{site.representative};
      if (site.other > 0) {  // the same ring named from its other crossing
        ChordPose swapped = site.representative;
        swapped.theta += M_PI;
        from.push_back(swapped);
      }
      for (const ChordPose& q0 : from) {
        const std::vector<ChordPose> door = findDoor(q0);
        for (const ChordPose& q : door) plane.add(q, true);
        if (!door.empty()) doorEnds_.insert(nodeAt(plane, door.back()));
        rep_.doors += !door.empty();
      }
    }
  }

  static int nodeAt(const PlaneRoadmap& plane, const ChordPose& q) {
    for (size_t n = 0; n < plane.nodes().size(); ++n)
      if ((plane.nodes()[n].q.centre - q.centre).norm() < 1e-12 && plane.nodes()[n].q.theta == q.theta) return static_cast<int>(n);
    return -1;
  }

  std::vector<ChordPose> findDoor(const ChordPose& q0) const {
    const double radius = layout_.ring().centreRadius;
    const int hole = chordVoids(layout_, q0.centre, q0.theta).p1;
    auto out = [&](const ChordPose& q) {
      const int v = chordVoids(layout_, q.centre, q.theta).p1;
      return v >= 0 && v != hole && chordValid(layout_, q.centre, q.theta, ChordMode::Hooked);
    };
    std::vector<ChordPose> best;
    double bestTravel = 1e18;
    // Slides: the chord translates, P1 moves t along u.
    const Eigen::Vector2d dirs[] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, q0.direction()};
    for (const Eigen::Vector2d& u : dirs)
      for (double t = kDoorStep; t < 2 * radius && t < bestTravel; t += kDoorStep) {
        ChordPose q = q0;
        q.centre += t * u;
        if (!chordValid(layout_, q.centre, q.theta, ChordMode::GapAtP1)) break;  // P2 hit something
        if (!out(q)) continue;
        q.centre += kDoorBeyond * u;
        if (!out(q) || !chordMotionValid(layout_, q0, q, ChordMode::GapAtP1)) break;
        best = {q0, q};
        bestTravel = t;
        break;
      }
    // Swings about P2: P1 moves on a circle of radius 2R; plane poses every kDoorSwingStep.
    const Eigen::Vector2d p2 = q0.p2(radius);
    for (int sense : {1, -1}) {
      std::vector<ChordPose> arc{q0};
      for (double phi = kDoorSwingStep / 8; phi < M_PI && 2 * radius * phi < bestTravel; phi += kDoorSwingStep / 8) {
        ChordPose q = q0;
        q.theta = q0.theta + sense * phi;
        q.centre = p2 + radius * q.direction();
        if (arc.size() * kDoorSwingStep <= phi + 1e-9) arc.push_back(q);
        if (!out(q)) continue;
        q.theta += sense * kDoorBeyond / (2 * radius);
        q.centre = p2 + radius * q.direction();
        if (!out(q)) break;
        arc.push_back(q);
        bool ok = true;
        for (size_t i = 0; i + 1 < arc.size() && ok; ++i) ok = chordMotionValid(layout_, arc[i], arc[i + 1], ChordMode::GapAtP1);
        if (ok) {
          best = arc;
          bestTravel = 2 * radius * phi;
        }
        break;
      }
    }
    return best;
  }

  // Both crossings outside and nothing between them: the ring can leave the plane along its normal.
  bool canExit(const ChordPose& q) const {
    const double radius = layout_.ring().centreRadius;
    const auto v = chordVoids(layout_, q.centre, q.theta);
    if (v.p1 != 0 || v.p2 != 0) return false;
    const Eigen::Vector2d a = q.p1(radius), c = q.p2(radius);
    if (layout_.segmentHitsMaterial(a, c, layout_.crossingRadius())) return false;
    for (int k = 0; k <= 40; ++k)
      if (!layout_.gapCrossingClear(a + (c - a) * (k / 40.0))) return false;
    return true;
  }

  std::optional<ChordPose> drawAt(const HookSite& site) {
    HookSampleOptions o;
    o.maxTilt = 0;
    o.maxNormalOffset = 0;
    const auto p = sampler_.sample(site, 1, rng_, o);
    if (!p) return std::nullopt;
    return projectToChord(*p, layout_.ring());
  }

  double spinAt(int k) const { return std::remainder(2 * M_PI * k / o_.spins, 2 * M_PI); }
  int gapAtP2Spin() const { return o_.spins / 2; }

  // Vertex id of (node, spin index, sign index) or -1.
  std::vector<int>& slots(int node) { return vertexOf_[node]; }
  int slot(int k, int s) const { return 2 * k + s; }

  bool motionOk(const sim::Pose& a, const sim::Pose& b) const {
    return checkRingMotionInterior(*world_, a, b, params_.resolution) == MotionCheck::Valid;
  }

  void addEdgeChecked(Build& b, int u, int v) {
    if (u < 0 || v < 0 || ptc_) return;
    if (motionOk(b.poses[u], b.poses[v])) {
      b.edges.emplace_back(u, v);
      ++rep_.liftedEdges;
    } else {
      ++rep_.rejectedEdges;
    }
  }

  void lift(const PlaneRoadmap& plane, Build& b) {
    const auto& nodes = plane.nodes();
    vertexOf_.assign(nodes.size(), std::vector<int>(2 * o_.spins, -1));
    for (size_t n = 0; n < nodes.size(); ++n)
      for (int k = 0; k < o_.spins; ++k) {
        const ChordMode mode = k == 0 ? ChordMode::GapAtP1 : k == gapAtP2Spin() ? ChordMode::GapAtP2 : ChordMode::Hooked;
        const int layer = mode == ChordMode::Hooked ? 0 : mode == ChordMode::GapAtP1 ? 1 : 2;
        if (!nodes[n].in[layer]) continue;
        for (int s = 0; s < 2; ++s) {
          ChordPose c = nodes[n].q;
          c.spin = spinAt(k);
          c.sign = s == 0 ? 1 : -1;
          const sim::Pose p = liftChord(c, layout_.ring());
          if (!world_->isValid(p)) {
            ++rep_.rejectedVertices;
            continue;
          }
          slots(static_cast<int>(n))[slot(k, s)] = static_cast<int>(b.poses.size());
          b.poses.push_back(p);
        }
      }
    // Spinning in place (hooked poses), then the plane edges at every spin they allow.
    for (size_t n = 0; n < nodes.size(); ++n)
      if (nodes[n].in[0])
        for (int k = 0; k < o_.spins; ++k)
          for (int s = 0; s < 2; ++s)
            addEdgeChecked(b, slots(static_cast<int>(n))[slot(k, s)], slots(static_cast<int>(n))[slot((k + 1) % o_.spins, s)]);
    for (const PlaneEdge& e : plane.edges())
      for (int k = 0; k < o_.spins; ++k) {
        if (e.layer == 1 && k != 0) continue;
        if (e.layer == 2 && k != gapAtP2Spin()) continue;
        for (int s = 0; s < 2; ++s) addEdgeChecked(b, slots(e.a)[slot(k, s)], slots(e.b)[slot(k, s)]);
      }
    rep_.liftedVertices = static_cast<int>(b.poses.size());
  }

  // Hooked-layer chord poses with both crossings outside and nothing between them can leave the
  // card plane along its normal: the ring's cut with the plane shrinks along the chord.
  void addExits(const PlaneRoadmap& plane, Build& b) {
    const double off = layout_.ring().boundRadius + layout_.halfThickness() + layout_.clearance() + 0.005;
    for (size_t n = 0; n < plane.nodes().size() && !ptc_; ++n) {
      const PlaneNode& node = plane.nodes()[n];
      if (!node.in[0] || !canExit(node.q)) continue;
      // At every spin where a door ends (the ring arrives with its gap at the crossing it just
      // passed), with the gap toward +z elsewhere.
      const bool door = doorEnds_.count(static_cast<int>(n)) > 0;
      for (int k = door ? 0 : o_.spins / 4; k < (door ? o_.spins : o_.spins / 4 + 1); ++k)
      for (int s = 0; s < 2; ++s) {
        const int from = slots(static_cast<int>(n))[slot(k, s)];
        if (from < 0) continue;
        for (double side : {-1.0, 1.0}) {
          ChordPose q = node.q;
          q.spin = spinAt(k);
          q.sign = s == 0 ? 1 : -1;
          const sim::Pose p = liftChord(q, layout_.ring(), side * off);
          if (!world_->isValid(p) || !motionOk(b.poses[from], p)) continue;
          b.edges.emplace_back(from, static_cast<int>(b.poses.size()));
          b.poses.push_back(p);
          ++rep_.exitVertices;
        }
      }
    }
  }

  // Free ring poses in front of, behind, above and beside the card, linked to what they see.
  void addFree(RingPlanner& planner) {
    const double clear = layout_.halfThickness() + layout_.ring().boundRadius;
    const Eigen::Vector3d lo(layout_.lo().x(), layout_.lo().y(), 0), hi(layout_.hi().x(), layout_.hi().y(), 0);
    const Eigen::Vector3d margin(0.05, 0.05, 0);
    const std::pair<Eigen::Vector3d, Eigen::Vector3d> regions[] = {
        {Eigen::Vector3d(lo.x(), lo.y(), -(clear + 0.15)), Eigen::Vector3d(hi.x(), hi.y() + 0.1, -(clear + 0.01))},
        {Eigen::Vector3d(lo.x(), lo.y(), clear + 0.01), Eigen::Vector3d(hi.x(), hi.y() + 0.1, clear + 0.15)},
        {Eigen::Vector3d(lo.x(), hi.y() + clear, -0.1), Eigen::Vector3d(hi.x(), hi.y() + clear + 0.1, 0.1)},
        {Eigen::Vector3d(lo.x() - clear - 0.1, lo.y(), -0.1), Eigen::Vector3d(lo.x() - clear, hi.y() + 0.1, 0.1)},
        {Eigen::Vector3d(hi.x() + clear, lo.y(), -0.1), Eigen::Vector3d(hi.x() + clear + 0.1, hi.y() + 0.1, 0.1)},
    };
    const int weights[] = {3, 3, 2, 1, 1};
    const int total = 10;
    for (int r = 0; r < 5; ++r)
      for (int i = 0; i < o_.freePoses * weights[r] / total && !ptc_; ++i) {
        const auto p = sampler_.sampleFree(regions[r].first, regions[r].second, rng_, 200);
        if (!p) continue;
        int linked = 0;
        const int v = planner.addVertex(*p, &linked);
        if (linked == 0) isolatedFree_.insert(v);  // sees nothing: dropped at the end, not grown
        ++rep_.freeVertices;
      }
  }

  // GrowRoadmap between each smaller component and the largest, a few rounds.
  void connect(RingPlanner& planner, const Roadmap& r) {
    for (int round = 0; round < o_.growRounds && r.componentCount() > 1 && !ptc_; ++round) {
      std::map<int, std::vector<int>> comps;
      for (int v = 0; v < r.vertexCount(); ++v) comps[r.component(v)].push_back(v);
      int main = comps.begin()->first;
      for (const auto& [c, vs] : comps)
        if (vs.size() > comps[main].size()) main = c;
      std::vector<std::vector<int>> others;
      for (const auto& [c, vs] : comps)
        if (c != main && !(vs.size() == 1 && isolatedFree_.count(vs.front()))) others.push_back(vs);
      std::sort(others.begin(), others.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
      for (const auto& vs : others) {
        if (ptc_) break;
        if (r.component(vs.front()) == r.component(comps[main].front())) continue;  // joined meanwhile
        // The pair: this component's vertex farthest off the card plane (the freest), and the
        // main component's vertex nearest to it.
        const double radius = world_->ringRadius();
        int a = vs.front(), b = -1;
        for (int u : vs)
          if (std::abs(r.vertex(u).p.z()) > std::abs(r.vertex(a).p.z())) a = u;
        double best = 1e18;
        for (int u : comps[main])
          if (r.component(u) != r.component(a))
            if (const double d = ringTravel(r.vertex(a), r.vertex(u), radius); d < best) best = d, b = u;
        if (b < 0) continue;
        int budget = o_.growIterations;
        const ob::PlannerTerminationCondition stop([&] { return --budget < 0 || ptc_(); });
        const GrowReport g = planner.grow(r.vertex(a), r.vertex(b), stop);
        ++rep_.growPairs;
        rep_.growConnected += g.connected || !g.interesting;
      }
    }
  }

  // Whatever could not be joined to the largest component is dropped (a query could not use it).
  void keepLargest(Roadmap& r) {
    std::map<int, int> size;
    for (int v = 0; v < r.vertexCount(); ++v) ++size[r.component(v)];
    int main = -1, best = -1;
    for (auto [c, n] : size)
      if (n > best) best = n, main = c;
    if (size.size() <= 1) return;
    std::vector<int> keep;
    for (int v = 0; v < r.vertexCount(); ++v)
      if (r.component(v) == main) keep.push_back(v);
    Roadmap kept = r.subgraph(keep);
    rep_.droppedVertices = r.vertexCount() - kept.vertexCount();
    r = std::move(kept);
  }

  std::shared_ptr<const RingWorld> world_;
  HookSampler sampler_;
  const CardLayout& layout_;
  const RingPlannerParams& params_;
  const AutoRoadmapOptions& o_;
  const ob::PlannerTerminationCondition& ptc_;
  AutoRoadmapReport& rep_;
  std::mt19937_64 rng_;
  std::vector<std::vector<int>> vertexOf_;
  std::set<int> isolatedFree_;
  std::set<int> doorEnds_;  // plane poses where a door ends
};

}  // namespace

AutoRoadmapReport buildAutoRoadmap(std::shared_ptr<const RingWorld> world, const RingPlannerParams& params,
                                   const AutoRoadmapOptions& options, const ob::PlannerTerminationCondition& ptc,
                                   Roadmap& out) {
  const auto t0 = Clock::now();
  AutoRoadmapReport rep;
  if (out.vertexCount() != 0) throw std::invalid_argument("buildAutoRoadmap: the roadmap must be empty");
  if (options.spins < 4 || options.spins % 4) throw std::invalid_argument("buildAutoRoadmap: spins must be a multiple of 4");
  AutoBuilder(std::move(world), params, options, ptc, rep).run(out);
  rep.vertices = out.vertexCount();
  rep.edges = out.edgeCount();
  rep.components = out.componentCount();
  rep.connected = rep.components == 1;
  rep.seconds = since(t0);
  if (ptc) rep.message = "stopped by the time limit; the roadmap holds what was built so far";
  else if (rep.sites.empty()) rep.message = "no hook site found: the ring cannot hook around this card";
  else rep.message = rep.droppedVertices ? "one component (" + std::to_string(rep.droppedVertices) +
                                               " vertices that could not be joined were dropped)"
                                         : "one component";
  return rep;
}

}  // namespace tangle::planner
