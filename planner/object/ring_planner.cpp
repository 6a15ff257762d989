#include "planner/object/ring_planner.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <climits>
#include <cmath>
#include <map>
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
  if (interiorValid(start, goal)) {
    res.waypoints = {start, goal};
  } else {
    const int n = roadmap_->vertexCount();
    if (n == 0) return fail("the roadmap is empty and start and goal do not see each other");
    // The graph searched: roadmap vertices 0..n-1, the start S = n and the goal G = n + 1, each
    // joined to its k nearest vertices by a candidate link. Links, like untrusted roadmap edges,
    // are collision-checked only when a route needs them (LazyPRM-style): a query checks the
    // one or two it uses, not all k.
    const int S = n, G = n + 1;
    auto pose = [&](int v) -> const sim::Pose& { return v == S ? start : v == G ? goal : roadmap_->vertex(v); };
    struct Link {
      int v;
      double cost;
      EdgeState state;
    };
    auto candidates = [&](const sim::Pose& end) {
      std::vector<Link> out;
      for (int v : roadmap_->nearest(end, params_.nearestK, radius))
        out.push_back({v, ringTravel(end, roadmap_->vertex(v), radius), EdgeState::Unknown});
      return out;
    };
    std::vector<Link> startLinks = candidates(start), goalLinks = candidates(goal);
    // Any other motion between two graph nodes (a shortcut tried by the greedy pass), checked at
    // most once per query even when the search is repeated.
    std::map<std::pair<int, int>, EdgeState> tried{{{S, G}, EdgeState::Invalid}};  // the direct attempt
    auto state = [&](int u, int v) -> EdgeState& {
      if (u > v) std::swap(u, v);
      if (u < n && (v == S || v == G)) {
        for (Link& l : v == S ? startLinks : goalLinks)
          if (l.v == u) return l.state;
      } else if (v < n && roadmap_->hasEdge(u, v)) {
        return edgeState(u, v);
      }
      return tried.try_emplace({u, v}, EdgeState::Unknown).first->second;
    };
    std::map<std::pair<int, int>, int> probed;  // bisection points already checked valid, per motion
    // Checks the motion u-v (once; up to `upTo` points of its bisection order) and returns its state.
    auto check = [&](int u, int v, int upTo = INT_MAX) {
      EdgeState& s = state(u, v);  // no edgeState() call below, so the reference stays valid
      if (s != EdgeState::Unknown) return s;
      MotionCheck r = MotionCheck::Invalid;
      if ((u >= n || vertexValid(u)) && (v >= n || vertexValid(v))) {
        int& done = probed[{std::min(u, v), std::max(u, v)}];
        r = checkRingMotionInterior(*world_, pose(u), pose(v), params_.resolution, done, upTo);
        done = upTo;
      }
      if (r == MotionCheck::Unfinished) return s;
      s = r == MotionCheck::Valid ? EdgeState::Valid : EdgeState::Invalid;
      if (s == EdgeState::Invalid && u < n && v < n && roadmap_->hasEdge(u, v)) ++res.edgesInvalidated;
      return s;
    };
    auto valid = [&](int u, int v) { return check(u, v) == EdgeState::Valid; };
    auto allBlocked = [](const std::vector<Link>& links) {
      return std::all_of(links.begin(), links.end(), [](const Link& l) { return l.state == EdgeState::Invalid; });
    };

    // Heuristic and edge costs, computed once per query however often the search is repeated.
    std::vector<double> heuristic(n + 2, -1);
    auto h = [&](int v) {
      if (heuristic[v] < 0) heuristic[v] = v == G ? 0 : ringTravel(pose(v), goal, radius);
      return heuristic[v];
    };
    std::vector<std::vector<double>> edgeCost(n);  // parallel to roadmap_->neighbours(u)
    auto costs = [&](int u) -> const std::vector<double>& {
      if (edgeCost[u].empty())
        for (int v : roadmap_->neighbours(u)) edgeCost[u].push_back(ringTravel(pose(u), pose(v), radius));
      return edgeCost[u];
    };

    for (;;) {
      if (ptc) return fail("time limit reached during the roadmap search");
      // A* (cost and heuristic ringTravel), skipping edges and links known blocked.
      std::vector<double> goalCost(n, -1), g(n + 2, INFINITY);
      for (const Link& l : goalLinks)
        if (l.state != EdgeState::Invalid) goalCost[l.v] = l.cost;
      std::vector<int> parent(n + 2, -1);
      using Item = std::pair<double, int>;
      std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
      g[S] = 0;
      open.emplace(h(S), S);
      std::vector<char> closed(n + 2, 0);
      auto relax = [&](int u, int v, double c) {
        if (g[u] + c < g[v]) {
          g[v] = g[u] + c;
          parent[v] = u;
          open.emplace(g[v] + h(v), v);
        }
      };
      while (!open.empty()) {
        const int u = open.top().second;
        open.pop();
        if (closed[u]) continue;
        closed[u] = 1;
        if (u == G) break;
        if (u == S) {
          for (const Link& l : startLinks)
            if (l.state != EdgeState::Invalid) relax(S, l.v, l.cost);
          continue;
        }
        if (goalCost[u] >= 0) relax(u, G, goalCost[u]);
        const auto& next = roadmap_->neighbours(u);
        const auto& cost = costs(u);
        for (size_t e = 0; e < next.size(); ++e)
          if (edgeState(u, next[e]) != EdgeState::Invalid) relax(u, next[e], cost[e]);
      }
      if (parent[G] < 0) {
        const std::string k = std::to_string(params_.nearestK);
        if (allBlocked(startLinks)) return fail("start cannot be connected to any of its " + k + " nearest roadmap vertices");
        if (allBlocked(goalLinks)) return fail("goal cannot be connected to any of its " + k + " nearest roadmap vertices");
        return fail("no path through the roadmap (" + std::to_string(res.edgesInvalidated) +
                    " roadmap edges blocked in this world)");
      }
      std::vector<int> route{G};
      while (route.back() != S) route.push_back(parent[route.back()]);
      std::reverse(route.begin(), route.end());

      // Probe the route's unknown segments first: a blocked one is usually found in a few checks,
      // and finding it before the greedy pass saves the shortcuts a re-route would make useless.
      bool blocked = false;
      for (size_t i = 0; i + 1 < route.size() && !blocked; ++i) {
        if (ptc) return fail("time limit reached while validating the route");
        blocked = check(route[i], route[i + 1], params_.probeChecks) == EdgeState::Invalid;
      }
      if (blocked) continue;

      // Greedy shortcut of the route, validating as it goes: from each node jump to the farthest
      // later node it sees, among the jumps that gain at least shortcutMinGain. Only when there
      // is none is the route's own next segment needed, and checked if unknown; a blocked one
      // means: search again.
      std::vector<double> along(route.size(), 0);  // route cost from S to each node
      for (size_t i = 0; i + 1 < route.size(); ++i)
        along[i + 1] = along[i] + ringTravel(pose(route[i]), pose(route[i + 1]), radius);
      std::vector<int> kept{S};
      for (size_t i = 0; i + 1 < route.size() && !blocked;) {
        size_t next = 0;
        // The gain of jumping from i to j never decreases with j (triangle inequality), so the
        // scan from the far end stops at the first j below shortcutMinGain.
        for (size_t j = route.size() - 1; j > i + 1; --j) {
          if (ptc) return fail("time limit reached while validating the route");
          if (along[j] - along[i] - ringTravel(pose(route[i]), pose(route[j]), radius) < params_.shortcutMinGain) break;
          if (valid(route[i], route[j])) {
            next = j;
            break;
          }
        }
        if (!next) {
          if (ptc) return fail("time limit reached while validating the route");
          if (!valid(route[i], route[i + 1])) {
            blocked = true;
            break;
          }
          next = i + 1;
        }
        kept.push_back(route[next]);
        i = next;
      }
      if (blocked) continue;
      res.roadmapPathEdges = static_cast<int>(route.size()) - 1;
      for (int v : kept) res.waypoints.push_back(pose(v));
      break;
    }
  }
  res.waypoints = shortcut(withoutRepeats(std::move(res.waypoints)), ptc);
  res.path = densify(res.waypoints);
  res.solved = true;
  res.seconds = since(t0);
  res.collisionChecks = world_->checks() - checks0;
  return res;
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
