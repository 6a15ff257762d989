#include "planner/object/ring_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "planner/object/card_layout.hpp"
#include "planner/object/chord_pose.hpp"
#include "planner/object/ring_query.hpp"

namespace tangle::planner {

namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Samplers of the RunPlanner (grow and the query-time growth); docs/ring-planner.md.
constexpr double kNearSigma = 0.03;   // Gaussian near an end: m in position, kNearSigma / R rad
constexpr double kChordSigma = 0.01;  // chord samples: m of crossing travel about the end's chord pose
constexpr double kChordShare = 0.5;   // query-time growth: share of chord samples ...
constexpr double kNearShare = 0.25;   // ... of Gaussian ones near an end (the rest uniform)
// Kept samples a query-time growth adds at least once the ends already share a component but the
// search found that component's route blocked (edges invalid in this world).
constexpr int kRegrowKept = 20;
}  // namespace

RingPlanner::~RingPlanner() = default;

RingPlanner::RingPlanner(std::shared_ptr<const RingWorld> world, std::shared_ptr<Roadmap> roadmap,
                         RingPlannerParams params, std::uint64_t seed)
    : world_(std::move(world)), roadmap_(std::move(roadmap)), params_(params), rng_(seed) {
  trustEdges_ = roadmap_->validated && !roadmap_->geometry.empty() && roadmap_->geometry == validationKey() &&
                !world_->hasExtraObstacles();
}

std::string RingPlanner::validationKey() const {
  char res[32];
  std::snprintf(res, sizeof res, "-resolution%.6g", params_.resolution);
  return world_->geometryFingerprint() + res;
}

void RingPlanner::stampGeometry() {
  if (roadmap_->vertexCount() == 0) {
    roadmap_->geometry = validationKey();
    roadmap_->validated = true;
  }
  if (!roadmap_->validated)
    throw std::invalid_argument("the roadmap's content does not match its validation hash (edited by hand, or an "
                                "old file): re-check it with `tangle roadmap info FILE --verify --restamp`");
  if (roadmap_->geometry != validationKey())
    throw std::invalid_argument("the roadmap was grown on another geometry or resolution (" + roadmap_->geometry +
                                "; this world: " + validationKey() + ")");
}

bool RingPlanner::motionValid(const sim::Pose& a, const sim::Pose& b) const {
  return checkRingMotion(*world_, a, b, params_.resolution);
}

bool RingPlanner::interiorValid(const sim::Pose& a, const sim::Pose& b) const {
  return checkRingMotionInterior(*world_, a, b, params_.resolution) == MotionCheck::Valid;
}

bool RingPlanner::vertexValid(int v) {
  if (trustEdges_) return true;  // grown on this very geometry: every vertex was checked valid
  if (static_cast<int>(vertexStates_.size()) < roadmap_->vertexCount())
    vertexStates_.resize(roadmap_->vertexCount(), EdgeState::Unknown);
  EdgeState& s = vertexStates_[v];
  if (s == EdgeState::Unknown) s = world_->isValid(roadmap_->vertex(v)) ? EdgeState::Valid : EdgeState::Invalid;
  return s == EdgeState::Valid;
}

RingPlanner::EdgeState& RingPlanner::edgeState(int a, int b) {
  if (a > b) std::swap(a, b);
  if (static_cast<int>(edgeStates_.size()) < roadmap_->vertexCount()) edgeStates_.resize(roadmap_->vertexCount());
  auto& row = edgeStates_[a];
  for (auto& [v, s] : row)
    if (v == b) return s;
  row.emplace_back(b, trustEdges_ ? EdgeState::Valid : EdgeState::Unknown);
  return row.back().second;
}

std::vector<std::pair<int, double>> RingPlanner::links(const sim::Pose& pose, int k,
                                                       const ob::PlannerTerminationCondition& ptc) const {
  std::vector<std::pair<int, double>> out;
  for (int v : roadmap_->nearest(pose, k, world_->ringRadius())) {
    if (ptc) break;
    if (motionValid(pose, roadmap_->vertex(v)))
      out.emplace_back(v, ringTravel(pose, roadmap_->vertex(v), world_->ringRadius()));
  }
  return out;
}

RingQueryResult RingPlanner::query(const sim::Pose& start, const sim::Pose& goal,
                                   const ob::PlannerTerminationCondition& ptc) {
  const auto t0 = Clock::now();
  const long checks0 = world_->checks();
  RingQueryResult res;
  auto done = [&](std::string phase, std::string why) {
    res.failedPhase = std::move(phase);
    res.failure = std::move(why);
    res.solved = res.failure.empty();
    res.seconds = since(t0);
    res.collisionChecks = world_->checks() - checks0;
    if (grown_) res.grownRoadmap = grown_;
    return res;
  };
  if (const auto c = world_->check(start); !c.valid) return done("start", "start pose in collision: " + world_->describe(c));
  if (const auto c = world_->check(goal); !c.valid) return done("goal", "goal pose in collision: " + world_->describe(c));

  // Direct motion first: free-space queries need no roadmap at all.
  if (interiorValid(start, goal)) {
    res.waypoints = {start, goal};
    res.answeredBy = "direct motion";
  } else {
    for (int round = 0;; ++round) {
      RoadmapQuery search(*this, start, goal, res);
      const auto outcome = search.run(ptc);
      if (outcome == RoadmapQuery::Outcome::Found) break;
      if (outcome == RoadmapQuery::Outcome::TimeUp)
        return done("roadmap search", std::string("time limit reached during the roadmap search") +
                                          (res.grownVertices ? " (after query-time growth)" : ""));
      const std::string why = roadmap_->vertexCount() == 0
                                  ? "the roadmap is empty and start and goal do not see each other"
                                  : search.whyNoRoute();
      if (!params_.growAtQuery) return done("roadmap search", why);
      if (!growForQuery(start, goal, search, round, ptc, res))
        return done("query-time growth", why + "; query-time growth did not connect them within the time limit (" +
                                             std::to_string(res.growthSamples) + " samples, +" +
                                             std::to_string(res.grownVertices) + " vertices in " +
                                             std::to_string(res.growthSeconds).substr(0, 5) + " s)");
    }
    res.answeredBy = res.grownVertices ? "roadmap + query-time growth" : "roadmap";
  }
  res.waypoints = shortcut(withoutRepeats(std::move(res.waypoints)), ptc);
  res.path = densify(res.waypoints);
  return done("", "");
}

void RingPlanner::addCheckedEdge(int a, int b) {
  if (roadmap_->addEdge(a, b) && !trustEdges_) edgeState(a, b) = EdgeState::Valid;
}

int RingPlanner::addCheckedVertex(const sim::Pose& p) {
  const int v = roadmap_->addVertex(p);
  if (!trustEdges_) {
    vertexStates_.resize(roadmap_->vertexCount(), EdgeState::Unknown);
    vertexStates_[v] = EdgeState::Valid;
  }
  return v;
}

bool RingPlanner::growForQuery(const sim::Pose& start, const sim::Pose& goal, const RoadmapQuery& search, int round,
                               const ob::PlannerTerminationCondition& ptc, RingQueryResult& res) {
  const auto t0 = Clock::now();
  res.growthPlanner = "Algorithm 1 RunPlanner on a copy of the roadmap: chord samples near the ends (their spin, the "
                      "gap at a crossing, or any), Gaussian near the ends, uniform; visibility rule";
  if (!grown_) {
    // The planner's roadmap (maybe shared with other planners, or a shipped file) is never
    // changed: the query grows its own copy, which keeps the source's trust on this key (what
    // is valid among extra obstacles is valid without them).
    grown_ = std::make_shared<Roadmap>(*roadmap_);
    grown_->validated = roadmap_->validated && !roadmap_->geometry.empty() && roadmap_->geometry == validationKey();
    roadmap_ = grown_;
  }
  const int v0 = roadmap_->vertexCount(), e0 = roadmap_->edgeCount();
  // Round 0: the ends become vertices, linked by what the search found valid and, checked now,
  // by the links it never needed to try. An end equal to a vertex is that vertex.
  auto endVertex = [&](const sim::Pose& end, bool isStart) {
    const auto near = roadmap_->nearest(end, 1, world_->ringRadius());
    if (!near.empty() && ringTravel(end, roadmap_->vertex(near[0]), world_->ringRadius()) < 1e-12) return near[0];
    const int v = addCheckedVertex(end);
    for (int u : search.linksWithState(isStart, EdgeState::Valid)) addCheckedEdge(v, u);
    for (int u : search.linksWithState(isStart, EdgeState::Unknown)) {
      if (ptc) break;
      if (vertexValid(u) && interiorValid(end, roadmap_->vertex(u))) addCheckedEdge(v, u);
    }
    return v;
  };
  if (round == 0) {
    growStart_ = endVertex(start, true);
    growGoal_ = endVertex(goal, false);
  }
  // The first samples are the ends' own chord poses (straightened), then the mixture.
  int drawn = 0;
  auto sampler = [&] { return sampleForQuery(start, goal, drawn++); };
  int kept = 0;
  res.growthSamples += sampleUntilJoined(growStart_, growGoal_, sampler, round == 0 ? 0 : kRegrowKept, ptc, &kept);
  res.grownVertices += roadmap_->vertexCount() - v0;
  res.grownEdges += roadmap_->edgeCount() - e0;
  res.growthSeconds += since(t0);
  return roadmap_->component(growStart_) == roadmap_->component(growGoal_) && !ptc;
}

template <class Sampler>
int RingPlanner::sampleUntilJoined(int s, int g, Sampler&& sampler, int enough, const ob::PlannerTerminationCondition& ptc,
                                   int* kept) {
  const double radius = world_->ringRadius();
  int drawn = 0;
  *kept = 0;
  while (!ptc && (roadmap_->component(s) != roadmap_->component(g) || *kept < enough)) {
    const sim::Pose q = sampler();
    ++drawn;
    if (!world_->isValid(q)) continue;
    std::vector<int> linked;
    std::set<int> comps;
    for (int v : roadmap_->nearest(q, params_.nearestK, radius)) {
      if (ringTravel(q, roadmap_->vertex(v), radius) > params_.maxEdgeTravel) break;
      if (comps.count(roadmap_->component(v))) continue;  // one link per component is enough
      if (vertexValid(v) && interiorValid(q, roadmap_->vertex(v))) {
        linked.push_back(v);
        comps.insert(roadmap_->component(v));
      }
    }
    if (comps.size() == 1) continue;  // adds nothing a vertex already gives
    const int v = addCheckedVertex(q);
    for (int u : linked) addCheckedEdge(v, u);
    ++*kept;
  }
  return drawn;
}

sim::Pose RingPlanner::sampleForQuery(const sim::Pose& start, const sim::Pose& goal, int index) {
  if (!layoutTried_) {
    layoutTried_ = true;
    try {
      layout_ = std::make_unique<CardLayout>(*world_);
    } catch (const std::exception&) {
      // A card the plane view cannot read (not made of boxes): no chord samples, the rest works.
    }
  }
  std::uniform_real_distribution<double> u(0, 1);
  // The ends' own chord poses first: the straightened ring, often one straight motion away.
  if (layout_ && index < 2)
    if (const auto c = projectToChord(index == 0 ? start : goal, layout_->ring())) return liftChord(*c, layout_->ring());
  const sim::Pose& end = u(rng_) < 0.5 ? start : goal;
  const double kind = u(rng_);
  if (layout_ && kind < kChordShare) {
    if (const auto c0 = projectToChord(end, layout_->ring())) {
      std::normal_distribution<double> n(0, 1);
      for (int attempt = 0; attempt < 10; ++attempt) {
        ChordPose c = *c0;
        c.centre += kChordSigma * Eigen::Vector2d(n(rng_), n(rng_));
        c.theta += kChordSigma / layout_->ring().centreRadius * n(rng_);
        const double spin = u(rng_);
        // A third keep the end's spin, a third put the gap at a crossing (the doors), a third any.
        if (spin >= 1.0 / 3 && spin < 2.0 / 3) c.spin = spin < 0.5 ? 0.0 : M_PI;
        else if (spin >= 2.0 / 3) c.spin = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng_);
        if (chordValid(*layout_, c.centre, c.theta, chordModeOfSpin(c.spin))) return liftChord(c, layout_->ring());
      }
    }
  }
  if (kind < kChordShare + kNearShare) return sampleNear(end, kNearSigma);
  return sampleUniform();
}

std::vector<sim::Pose> RingPlanner::withoutRepeats(std::vector<sim::Pose> w) const {
  // A roadmap vertex that coincides with the start or the goal (the shipped roadmap holds the
  // scenario poses) leaves a zero-length segment; drop it, keeping the exact ends.
  const double radius = world_->ringRadius();
  std::vector<sim::Pose> out{w.front()};
  for (size_t k = 1; k < w.size(); ++k) {
    const bool same = ringTravel(out.back(), w[k], radius) < 1e-12;
    if (k + 1 < w.size()) {
      if (!same) out.push_back(w[k]);
    } else if (same && out.size() > 1) {
      out.back() = w[k];
    } else {
      out.push_back(w[k]);
    }
  }
  return out;
}

std::vector<sim::Pose> RingPlanner::shortcut(std::vector<sim::Pose> path, const ob::PlannerTerminationCondition& ptc) {
  // Random shortcuts between points part-way along two segments (not only vertices), after the
  // greedy pass over the route. The new ends lie on validated segments but are not themselves
  // checked poses, so they are checked too (the clearance argument needs checked ends) — after
  // the interior, which rejects most attempts within a few checks.
  const double radius = world_->ringRadius();
  for (int attempt = 0; attempt < params_.shortcutAttempts && path.size() > 2 && !ptc; ++attempt) {
    std::uniform_int_distribution<size_t> seg(0, path.size() - 2);
    size_t a = seg(rng_), b = seg(rng_);
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    std::uniform_real_distribution<double> u(0, 1);
    const double ta = u(rng_), tb = u(rng_);
    const sim::Pose pa = interpolate(path[a], path[a + 1], ta), pb = interpolate(path[b], path[b + 1], tb);
    double before = ringTravel(pa, path[a + 1], radius) + ringTravel(path[b], pb, radius);
    for (size_t k = a + 1; k < b; ++k) before += ringTravel(path[k], path[k + 1], radius);
    if (ringTravel(pa, pb, radius) > before - params_.shortcutMinGain) continue;
    if (!interiorValid(pa, pb) || !world_->isValid(pa) || !world_->isValid(pb)) continue;
    std::vector<sim::Pose> next(path.begin(), path.begin() + static_cast<long>(a) + 1);
    next.push_back(pa);
    next.push_back(pb);
    next.insert(next.end(), path.begin() + static_cast<long>(b) + 1, path.end());
    path = std::move(next);
  }
  return path;
}

std::vector<sim::Pose> RingPlanner::densify(const std::vector<sim::Pose>& w) const {
  std::vector<sim::Pose> out{w.front()};
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double travel = ringTravel(w[i], w[i + 1], world_->ringRadius());
    const double angle = sim::angleBetween(w[i].q, w[i + 1].q);
    const int n = std::max({1, static_cast<int>(std::ceil(travel / params_.densifyStep)),
                            static_cast<int>(std::ceil(angle / params_.densifyAngle))});
    for (int k = 1; k <= n; ++k) out.push_back(interpolate(w[i], w[i + 1], static_cast<double>(k) / n));
  }
  return out;
}

sim::Pose RingPlanner::sampleUniform() {
  sim::Pose p;
  for (int i = 0; i < 3; ++i)
    p.p[i] = std::uniform_real_distribution<double>(params_.boundLow[i], params_.boundHigh[i])(rng_);
  // Uniform rotation from four Gaussians through our one generator (not Eigen's rand()).
  std::normal_distribution<double> n(0, 1);
  p.q = Eigen::Quaterniond(n(rng_), n(rng_), n(rng_), n(rng_)).normalized();
  return p;
}

sim::Pose RingPlanner::sampleNear(const sim::Pose& c, double sigma) {
  std::normal_distribution<double> n(0, 1);
  sim::Pose p;
  p.p = c.p + sigma * Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
  const Eigen::Vector3d w = (sigma / world_->ringRadius()) * Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
  p.q = (Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX())) * c.q)
            .normalized();
  return p;
}

int RingPlanner::addVertex(const sim::Pose& pose, int* linked) {
  stampGeometry();
  if (const auto c = world_->check(pose); !c.valid)
    throw std::invalid_argument("pose in collision: " + world_->describe(c));
  const auto near = links(pose, params_.nearestK, ob::plannerNonTerminatingCondition());
  const int v = roadmap_->addVertex(pose);
  for (auto [u, c] : near) roadmap_->addEdge(v, u);
  if (linked) *linked = static_cast<int>(near.size());
  return v;
}

GrowReport RingPlanner::grow(const sim::Pose& start, const sim::Pose& goal, const ob::PlannerTerminationCondition& ptc) {
  const auto t0 = Clock::now();
  GrowReport rep;
  auto finish = [&](std::string msg) {
    rep.vertices = roadmap_->vertexCount();
    rep.edges = roadmap_->edgeCount();
    rep.components = roadmap_->componentCount();
    rep.seconds = since(t0);
    rep.message = std::move(msg);
    return rep;
  };
  stampGeometry();
  for (const auto* p : {&start, &goal})
    if (const auto c = world_->check(*p); !c.valid)
      throw std::invalid_argument(std::string(p == &start ? "start" : "goal") + " pose in collision: " + world_->describe(c));

  // Algorithm 1: which components can the start and the goal be linked to?
  const auto startLinks = links(start, params_.nearestK, ptc);
  const auto goalLinks = links(goal, params_.nearestK, ptc);
  std::set<int> startComps, goalComps;
  for (auto [v, c] : startLinks) startComps.insert(roadmap_->component(v));
  for (auto [v, c] : goalLinks) goalComps.insert(roadmap_->component(v));
  for (int c : startComps)
    if (goalComps.count(c)) return finish("not interesting: start and goal already link to one component; discarded");
  rep.interesting = true;

  const int e0 = roadmap_->edgeCount(), v0 = roadmap_->vertexCount();
  // A pose already in the roadmap (a person re-using a vertex) is not added twice.
  auto place = [&](const sim::Pose& p, const std::vector<std::pair<int, double>>& near) {
    if (!near.empty() && near.front().second < 1e-12) return near.front().first;
    const int v = roadmap_->addVertex(p);
    for (auto [u, c] : near) roadmap_->addEdge(v, u);
    return v;
  };
  const int s = place(start, startLinks);
  const int g = place(goal, goalLinks);
  if (motionValid(start, goal)) roadmap_->addEdge(s, g);

  // RunPlanner: sample (half near the pair, half uniformly) until start and goal share a
  // component, keeping a sample only if it links two components or starts a new one near the
  // pair (visibility-PRM rule), so the roadmap stays small.
  std::bernoulli_distribution nearPair(0.5), pickStart(0.5);
  auto sampler = [&] { return nearPair(rng_) ? sampleNear(pickStart(rng_) ? start : goal, kNearSigma) : sampleUniform(); };
  int kept = 0;
  sampleUntilJoined(s, g, sampler, 0, ptc, &kept);
  rep.addedVertices = roadmap_->vertexCount() - v0;
  rep.addedEdges = roadmap_->edgeCount() - e0;
  rep.connected = roadmap_->component(s) == roadmap_->component(g);
  return finish(rep.connected ? "start and goal added and connected"
                              : "start and goal added; not yet connected (time limit) — place more poses");
}

}  // namespace tangle::planner
