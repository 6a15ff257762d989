#include "planner/object/ring_query.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace tangle::planner {

namespace ob = ompl::base;

RoadmapQuery::RoadmapQuery(RingPlanner& planner, const sim::Pose& start, const sim::Pose& goal, RingQueryResult& result)
    : planner_(planner),
      roadmap_(*planner.roadmap_),
      start_(start),
      goal_(goal),
      res_(result),
      n_(roadmap_.vertexCount()),
      S_(n_),
      G_(n_ + 1),
      radius_(planner.world_->ringRadius()),
      heuristic_(n_ + 2, -1),
      edgeCost_(n_) {
  startLinks_ = candidates(start);
  goalLinks_ = candidates(goal);
  tried_[{S_, G_}] = EdgeState::Invalid;  // the caller tried the direct motion
}

std::vector<RoadmapQuery::Link> RoadmapQuery::candidates(const sim::Pose& end) const {
  std::vector<Link> out;
  for (int v : roadmap_.nearest(end, planner_.params_.nearestK, radius_))
    out.push_back({v, ringTravel(end, roadmap_.vertex(v), radius_), EdgeState::Unknown});
  return out;
}

const sim::Pose& RoadmapQuery::pose(int v) const { return v == S_ ? start_ : v == G_ ? goal_ : roadmap_.vertex(v); }

RoadmapQuery::EdgeState& RoadmapQuery::state(int u, int v) {
  if (u > v) std::swap(u, v);
  if (u < n_ && (v == S_ || v == G_)) {
    for (Link& l : v == S_ ? startLinks_ : goalLinks_)
      if (l.v == u) return l.state;
  } else if (v < n_ && roadmap_.hasEdge(u, v)) {
    return planner_.edgeState(u, v);
  }
  return tried_.try_emplace({u, v}, EdgeState::Unknown).first->second;
}

RoadmapQuery::EdgeState RoadmapQuery::check(int u, int v, int upTo) {
  EdgeState& s = state(u, v);  // no edgeState() call below, so the reference stays valid
  if (s != EdgeState::Unknown) return s;
  MotionCheck r = MotionCheck::Invalid;
  if ((u >= n_ || planner_.vertexValid(u)) && (v >= n_ || planner_.vertexValid(v))) {
    int& done = probed_[{std::min(u, v), std::max(u, v)}];
    r = checkRingMotionInterior(*planner_.world_, pose(u), pose(v), planner_.params_.resolution, done, upTo);
    done = upTo;
  }
  if (r == MotionCheck::Unfinished) return s;
  s = r == MotionCheck::Valid ? EdgeState::Valid : EdgeState::Invalid;
  if (s == EdgeState::Invalid && u < n_ && v < n_ && roadmap_.hasEdge(u, v)) ++res_.edgesInvalidated;
  return s;
}

double RoadmapQuery::heuristic(int v) {
  if (heuristic_[v] < 0) heuristic_[v] = v == G_ ? 0 : ringTravel(pose(v), goal_, radius_);
  return heuristic_[v];
}

const std::vector<double>& RoadmapQuery::costs(int u) {
  if (edgeCost_[u].empty())
    for (int v : roadmap_.neighbours(u)) edgeCost_[u].push_back(ringTravel(pose(u), pose(v), radius_));
  return edgeCost_[u];
}

std::vector<int> RoadmapQuery::astar() {
  std::vector<double> goalCost(n_, -1), g(n_ + 2, INFINITY);
  for (const Link& l : goalLinks_)
    if (l.state != EdgeState::Invalid) goalCost[l.v] = l.cost;
  std::vector<int> parent(n_ + 2, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  g[S_] = 0;
  open.emplace(heuristic(S_), S_);
  std::vector<char> closed(n_ + 2, 0);
  auto relax = [&](int u, int v, double c) {
    if (g[u] + c < g[v]) {
      g[v] = g[u] + c;
      parent[v] = u;
      open.emplace(g[v] + heuristic(v), v);
    }
  };
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == G_) break;
    if (u == S_) {
      for (const Link& l : startLinks_)
        if (l.state != EdgeState::Invalid) relax(S_, l.v, l.cost);
      continue;
    }
    if (goalCost[u] >= 0) relax(u, G_, goalCost[u]);
    const auto& next = roadmap_.neighbours(u);
    const auto& cost = costs(u);
    for (size_t e = 0; e < next.size(); ++e)
      if (planner_.edgeState(u, next[e]) != EdgeState::Invalid) relax(u, next[e], cost[e]);
  }
  if (parent[G_] < 0) return {};
  std::vector<int> route{G_};
  while (route.back() != S_) route.push_back(parent[route.back()]);
  std::reverse(route.begin(), route.end());
  return route;
}

bool RoadmapQuery::probe(const std::vector<int>& route, const ob::PlannerTerminationCondition& ptc, bool* timeUp) {
  // A blocked segment is usually found in a few checks; finding it before the greedy pass saves
  // the shortcuts a re-route would make useless.
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    if (ptc) return !(*timeUp = true);
    if (check(route[i], route[i + 1], planner_.params_.probeChecks) == EdgeState::Invalid) return false;
  }
  return true;
}

bool RoadmapQuery::shortcutRoute(const std::vector<int>& route, const ob::PlannerTerminationCondition& ptc,
                                 std::vector<int>* kept, bool* timeUp) {
  // From each node jump to the farthest later node it sees, among the jumps that gain at least
  // shortcutMinGain. Only when there is none is the route's own next segment needed, and checked
  // if unknown; a blocked one means: search again.
  std::vector<double> along(route.size(), 0);  // route cost from S to each node
  for (size_t i = 0; i + 1 < route.size(); ++i)
    along[i + 1] = along[i] + ringTravel(pose(route[i]), pose(route[i + 1]), radius_);
  *kept = {S_};
  for (size_t i = 0; i + 1 < route.size();) {
    size_t next = 0;
    // The gain of jumping from i to j never decreases with j (triangle inequality), so the scan
    // from the far end stops at the first j below shortcutMinGain.
    for (size_t j = route.size() - 1; j > i + 1; --j) {
      if (ptc) return !(*timeUp = true);
      if (along[j] - along[i] - ringTravel(pose(route[i]), pose(route[j]), radius_) < planner_.params_.shortcutMinGain)
        break;
      if (valid(route[i], route[j])) {
        next = j;
        break;
      }
    }
    if (!next) {
      if (ptc) return !(*timeUp = true);
      if (!valid(route[i], route[i + 1])) return false;
      next = i + 1;
    }
    kept->push_back(route[next]);
    i = next;
  }
  return true;
}

RoadmapQuery::Outcome RoadmapQuery::run(const ob::PlannerTerminationCondition& ptc) {
  for (;;) {
    if (ptc) return Outcome::TimeUp;
    const std::vector<int> route = astar();
    if (route.empty()) return Outcome::NoRoute;
    bool timeUp = false;
    std::vector<int> kept;
    const bool ok = probe(route, ptc, &timeUp) && shortcutRoute(route, ptc, &kept, &timeUp);
    if (timeUp) return Outcome::TimeUp;
    if (!ok) continue;  // a segment was blocked: search again without it
    res_.roadmapPathEdges = static_cast<int>(route.size()) - 1;
    res_.waypoints.clear();
    for (int v : kept) res_.waypoints.push_back(pose(v));
    return Outcome::Found;
  }
}

std::string RoadmapQuery::whyNoRoute() const {
  auto allBlocked = [](const std::vector<Link>& links) {
    return std::all_of(links.begin(), links.end(), [](const Link& l) { return l.state == EdgeState::Invalid; });
  };
  const std::string k = std::to_string(planner_.params_.nearestK);
  if (allBlocked(startLinks_)) return "start cannot be connected to any of its " + k + " nearest roadmap vertices";
  if (allBlocked(goalLinks_)) return "goal cannot be connected to any of its " + k + " nearest roadmap vertices";
  return "no path through the roadmap (" + std::to_string(res_.edgesInvalidated) + " roadmap edges blocked in this world)";
}

std::vector<int> RoadmapQuery::linksWithState(bool start, EdgeState state) const {
  std::vector<int> out;
  for (const Link& l : start ? startLinks_ : goalLinks_)
    if (l.state == state) out.push_back(l.v);
  return out;
}

}  // namespace tangle::planner
