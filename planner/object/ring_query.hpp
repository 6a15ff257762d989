#pragma once
// One query's search through the roadmap, RingPlanner::query's middle part: the graph of the
// roadmap's vertices plus the start S and the goal G, each joined to its k nearest vertices by a
// candidate link; links and untrusted edges are collision-checked only when a route needs them
// (LazyPRM-style); A*, a cheap probe of the route's unknown segments, then a greedy shortcut
// pass that validates as it goes. Internal to planner/object (docs/ring-planner.md, "A query").
#include <ompl/base/PlannerTerminationCondition.h>

#include <climits>
#include <map>
#include <string>
#include <vector>

#include "planner/object/ring_planner.hpp"

namespace tangle::planner {

class RoadmapQuery {
 public:
  // Start and goal must be valid poses (the caller checked them).
  RoadmapQuery(RingPlanner& planner, const sim::Pose& start, const sim::Pose& goal, RingQueryResult& result);

  enum class Outcome { Found, NoRoute, TimeUp };
  // Searches until a route survives validation (then its shortcut waypoints are in
  // result.waypoints), no route is left, or `ptc` fires.
  Outcome run(const ompl::base::PlannerTerminationCondition& ptc);
  // After NoRoute: which end could not be linked, or that the roadmap has no route.
  std::string whyNoRoute() const;
  // After NoRoute or TimeUp, for the growth that follows: the links of an end whose motion was
  // found valid, and those never checked (vertex indices).
  std::vector<int> linksWithState(bool start, RingPlanner::EdgeState state) const;

 private:
  using EdgeState = RingPlanner::EdgeState;
  struct Link {
    int v;
    double cost;
    EdgeState state;
  };
  std::vector<Link> candidates(const sim::Pose& end) const;
  const sim::Pose& pose(int v) const;
  EdgeState& state(int u, int v);
  // Checks the motion u-v (once; up to `upTo` points of its bisection order) and returns its state.
  EdgeState check(int u, int v, int upTo = INT_MAX);
  bool valid(int u, int v) { return check(u, v) == EdgeState::Valid; }
  double heuristic(int v);
  const std::vector<double>& costs(int u);
  // A* (cost and heuristic ringTravel) skipping what is known blocked; empty when no route.
  std::vector<int> astar();
  // Probes each unknown segment of the route with a few points: false when one is blocked.
  bool probe(const std::vector<int>& route, const ompl::base::PlannerTerminationCondition& ptc, bool* timeUp);
  // The greedy shortcut pass over a route; false when one of its own segments is blocked.
  bool shortcutRoute(const std::vector<int>& route, const ompl::base::PlannerTerminationCondition& ptc,
                     std::vector<int>* kept, bool* timeUp);

  RingPlanner& planner_;
  const Roadmap& roadmap_;
  const sim::Pose &start_, &goal_;
  RingQueryResult& res_;
  const int n_, S_, G_;  // the graph: roadmap vertices 0..n-1, S = n, G = n + 1
  const double radius_;
  std::vector<Link> startLinks_, goalLinks_;
  // Any other motion between two graph nodes (a shortcut tried by the greedy pass), checked at
  // most once per query even when the search is repeated.
  std::map<std::pair<int, int>, EdgeState> tried_;
  std::map<std::pair<int, int>, int> probed_;  // bisection points already checked valid, per motion
  std::vector<double> heuristic_;
  std::vector<std::vector<double>> edgeCost_;  // parallel to roadmap.neighbours(u)
};

}  // namespace tangle::planner
