#include "planner/object/ring_planner.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <queue>
#include <set>
#include <stdexcept>

namespace tangle::planner {

namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

RingPlanner::RingPlanner(std::shared_ptr<const RingWorld> world, std::shared_ptr<Roadmap> roadmap,
                         RingPlannerParams params, std::uint64_t seed)
    : world_(std::move(world)), roadmap_(std::move(roadmap)), params_(params), rng_(seed) {
  trustEdges_ = !roadmap_->geometry.empty() && roadmap_->geometry == validationKey() && !world_->hasExtraObstacles();
}

std::string RingPlanner::validationKey() const {
  char res[32];
  std::snprintf(res, sizeof res, "-resolution%.6g", params_.resolution);
  return world_->geometryFingerprint() + res;
}

void RingPlanner::stampGeometry() {
  if (roadmap_->vertexCount() == 0) roadmap_->geometry = validationKey();
  if (roadmap_->geometry != validationKey())
    throw std::invalid_argument("the roadmap was grown on another geometry or resolution (" + roadmap_->geometry +
                                "; this world: " + validationKey() + ")");
}

bool RingPlanner::motionValid(const sim::Pose& a, const sim::Pose& b) const {
  return checkRingMotion(*world_, a, b, params_.resolution);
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
                                                       const ob::PlannerTerminationCondition& ptc,
                                                       int maxLinks) const {
  std::vector<std::pair<int, double>> out;
  for (int v : roadmap_->nearest(pose, k, world_->ringRadius())) {
    if (ptc || static_cast<int>(out.size()) >= maxLinks) break;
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
  auto fail = [&](std::string why) {
    res.failure = std::move(why);
    res.seconds = since(t0);
    res.collisionChecks = world_->checks() - checks0;
    return res;
  };
  if (const auto c = world_->check(start); !c.valid) return fail("start pose in collision: " + world_->describe(c));
  if (const auto c = world_->check(goal); !c.valid) return fail("goal pose in collision: " + world_->describe(c));
  const double radius = world_->ringRadius();

  // Direct motion first: free-space queries need no roadmap at all.
  if (motionValid(start, goal)) {
    res.waypoints = {start, goal};
  } else {
    const int n = roadmap_->vertexCount();
    if (n == 0) return fail("the roadmap is empty and start and goal do not see each other");
    const auto startLinks = links(start, params_.nearestK, ptc, params_.queryLinks);
    if (ptc) return fail("time limit reached while connecting the start to the roadmap");
    if (startLinks.empty())
      return fail("start cannot be connected to any of its " + std::to_string(params_.nearestK) +
                  " nearest roadmap vertices");
    const auto goalLinks = links(goal, params_.nearestK, ptc, params_.queryLinks);
    if (ptc) return fail("time limit reached while connecting the goal to the roadmap");
    if (goalLinks.empty())
      return fail("goal cannot be connected to any of its " + std::to_string(params_.nearestK) +
                  " nearest roadmap vertices");

    // A* over roadmap vertices + virtual start (n) and goal (n + 1); roadmap edges are checked
    // lazily in this world (obstacles may block them); blocked ones are skipped on re-search.
    const int S = n, G = n + 1;
    auto pose = [&](int v) -> const sim::Pose& { return v == S ? start : v == G ? goal : roadmap_->vertex(v); };
    std::vector<double> goalCost(n, -1);
    for (auto [v, c] : goalLinks) goalCost[v] = c;
    for (;;) {
      if (ptc) return fail("time limit reached during the roadmap search");
      std::vector<double> g(n + 2, INFINITY);
      std::vector<int> parent(n + 2, -1);
      using Item = std::pair<double, int>;
      std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
      g[S] = 0;
      open.emplace(ringTravel(start, goal, radius), S);
      std::vector<char> closed(n + 2, 0);
      auto relax = [&](int u, int v, double c) {
        if (g[u] + c < g[v]) {
          g[v] = g[u] + c;
          parent[v] = u;
          open.emplace(g[v] + (v == G ? 0 : ringTravel(pose(v), goal, radius)), v);
        }
      };
      while (!open.empty()) {
        const int u = open.top().second;
        open.pop();
        if (closed[u]) continue;
        closed[u] = 1;
        if (u == G) break;
        if (u == S) {
          for (auto [v, c] : startLinks) relax(S, v, c);
          continue;
        }
        if (goalCost[u] >= 0) relax(u, G, goalCost[u]);
        for (int v : roadmap_->neighbours(u))
          if (edgeState(u, v) != EdgeState::Invalid) relax(u, v, ringTravel(pose(u), pose(v), radius));
      }
      if (parent[G] < 0)
        return fail("no path through the roadmap (" + std::to_string(res.edgesInvalidated) +
                    " roadmap edges blocked in this world)");
      std::vector<int> route{G};
      while (route.back() != S) route.push_back(parent[route.back()]);
      std::reverse(route.begin(), route.end());
      // Validate the roadmap edges on the route, cheapest first to fail is unknown: go in order.
      bool blocked = false;
      for (size_t i = 1; i + 2 < route.size() && !blocked; ++i) {
        EdgeState& s = edgeState(route[i], route[i + 1]);
        if (s == EdgeState::Unknown) s = motionValid(pose(route[i]), pose(route[i + 1])) ? EdgeState::Valid : EdgeState::Invalid;
        if (s == EdgeState::Invalid) {
          ++res.edgesInvalidated;
          blocked = true;
        }
        if (ptc) return fail("time limit reached while validating roadmap edges");
      }
      if (blocked) continue;
      res.roadmapPathEdges = static_cast<int>(route.size()) - 1;
      for (int v : route) res.waypoints.push_back(pose(v));
      break;
    }
  }
  res.waypoints = shortcut(std::move(res.waypoints), ptc);
  res.path = densify(res.waypoints);
  res.solved = true;
  res.seconds = since(t0);
  res.collisionChecks = world_->checks() - checks0;
  return res;
}

std::vector<sim::Pose> RingPlanner::shortcut(std::vector<sim::Pose> path, const ob::PlannerTerminationCondition& ptc) {
  // Greedy pass from each waypoint to the farthest visible one, then random pairs.
  std::vector<sim::Pose> out{path.front()};
  for (size_t i = 0; i + 1 < path.size();) {
    size_t next = i + 1;
    for (size_t j = path.size() - 1; j > i + 1 && !ptc; --j)
      if (motionValid(path[i], path[j])) {
        next = j;
        break;
      }
    out.push_back(path[next]);
    i = next;
  }
  path = std::move(out);
  for (int attempt = 0; attempt < params_.shortcutAttempts && path.size() > 2 && !ptc; ++attempt) {
    // Shortcut between points part-way along two segments (not only vertices).
    std::uniform_int_distribution<size_t> seg(0, path.size() - 2);
    size_t a = seg(rng_), b = seg(rng_);
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    std::uniform_real_distribution<double> u(0, 1);
    const double ta = u(rng_), tb = u(rng_);
    const sim::Pose pa = interpolate(path[a], path[a + 1], ta), pb = interpolate(path[b], path[b + 1], tb);
    const double radius = world_->ringRadius();
    double before = ringTravel(pa, path[a + 1], radius) + ringTravel(path[b], pb, radius);
    for (size_t k = a + 1; k < b; ++k) before += ringTravel(path[k], path[k + 1], radius);
    if (ringTravel(pa, pb, radius) >= before - 1e-9 || !motionValid(pa, pb)) continue;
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
  // component. A sample is kept only if it links two components or starts a new one near the
  // pair (visibility-PRM rule), so the roadmap stays small.
  const double radius = world_->ringRadius();
  std::bernoulli_distribution nearPair(0.5), pickStart(0.5);
  while (roadmap_->component(s) != roadmap_->component(g) && !ptc) {
    const sim::Pose q = nearPair(rng_) ? sampleNear(pickStart(rng_) ? start : goal, 0.03) : sampleUniform();
    if (!world_->isValid(q)) continue;
    std::vector<int> linked;
    std::set<int> comps;
    for (int v : roadmap_->nearest(q, params_.nearestK, radius)) {
      if (ringTravel(q, roadmap_->vertex(v), radius) > params_.maxEdgeTravel) break;
      if (comps.count(roadmap_->component(v))) continue;  // one link per component is enough
      if (motionValid(q, roadmap_->vertex(v))) {
        linked.push_back(v);
        comps.insert(roadmap_->component(v));
      }
    }
    if (comps.size() == 1) continue;  // adds nothing a vertex already gives
    const int v = roadmap_->addVertex(q);
    for (int u : linked) roadmap_->addEdge(v, u);
  }
  rep.addedVertices = roadmap_->vertexCount() - v0;
  rep.addedEdges = roadmap_->edgeCount() - e0;
  rep.connected = roadmap_->component(s) == roadmap_->component(g);
  return finish(rep.connected ? "start and goal added and connected"
                              : "start and goal added; not yet connected (time limit) — place more poses");
}

}  // namespace tangle::planner
