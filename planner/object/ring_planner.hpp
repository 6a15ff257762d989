#pragma once
// Level 1: ring queries through the persistent roadmap, Algorithm 1 (GrowRoadmap), and its
// RunPlanner at query time when the roadmap's straight links do not reach.
#include <ompl/base/PlannerTerminationCondition.h>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "planner/object/ring_space.hpp"
#include "planner/object/roadmap.hpp"

namespace tangle::planner {

class CardLayout;
class RoadmapQuery;

struct RingQueryResult {
  bool solved = false;
  std::string failure;              // why not, when !solved
  // Which phase failed: "start", "goal" (a pose in collision), "roadmap search" (time limit while
  // searching or validating), "query-time growth" (not connected within the time limit).
  std::string failedPhase;
  // How it was answered: "direct motion", "roadmap" (the straight links reached the roadmap), or
  // "roadmap + query-time growth" (Algorithm 1's RunPlanner added vertices first).
  std::string answeredBy;
  std::vector<sim::Pose> waypoints; // card frame, after shortcutting (roadmap vertices + ends)
  std::vector<sim::Pose> path;      // card frame, densified (params.densifyStep / densifyAngle)
  double seconds = 0;
  int roadmapPathEdges = 0;         // edges of the A* route (links included) before shortcutting
  int edgesInvalidated = 0;         // roadmap edges found blocked in this world (lazy check)
  long collisionChecks = 0;
  // Query-time growth (zero when the roadmap's links sufficed).
  int grownVertices = 0, grownEdges = 0;  // added to the query's copy of the roadmap (ends included)
  int growthSamples = 0;                  // samples drawn (valid or not)
  double growthSeconds = 0;
  std::string growthPlanner;              // the sampling planner and its samplers
  // The roadmap the query grew (a copy: the planner's roadmap is never changed); null when it did
  // not grow. `tangle ring --keep-grown FILE` saves it.
  std::shared_ptr<const Roadmap> grownRoadmap;
};

struct GrowReport {
  bool interesting = false;  // false: start and goal already linked one component, discarded
  bool connected = false;    // start and goal ended in one component
  int addedVertices = 0, addedEdges = 0;
  int vertices = 0, edges = 0, components = 0;
  double seconds = 0;
  std::string message;
};

class RingPlanner {
 public:
  RingPlanner(std::shared_ptr<const RingWorld> world, std::shared_ptr<Roadmap> roadmap,
              RingPlannerParams params, std::uint64_t seed);
  ~RingPlanner();

  const RingPlannerParams& params() const { return params_; }
  // The roadmap queries run on: the one given, or the query's grown copy after a growth.
  const Roadmap& roadmap() const { return *roadmap_; }

  // Connects start and goal through the roadmap (A* with lazy edge validation in this world);
  // when the straight links cannot join them, grows a private copy of the roadmap (Algorithm 1's
  // RunPlanner: near-end chord and door samples, Gaussian and uniform ones) within what is left
  // of `ptc`, then searches again; shortcuts and densifies. On failure says why and which phase.
  RingQueryResult query(const sim::Pose& start, const sim::Pose& goal,
                        const ompl::base::PlannerTerminationCondition& ptc);

  // Algorithm 1: one human-chosen start/goal pair.
  GrowReport grow(const sim::Pose& start, const sim::Pose& goal,
                  const ompl::base::PlannerTerminationCondition& ptc);

  // Adds one vertex, linked to its k nearest vertices by valid motions. Throws InputError-free
  // std::invalid_argument when the pose itself collides (caller reports it).
  int addVertex(const sim::Pose& pose, int* linked = nullptr);

  bool motionValid(const sim::Pose& a, const sim::Pose& b) const;

  // What a roadmap's edges were validated against: geometry, clearance and resolution.
  std::string validationKey() const;
  // True when the roadmap's edges are used without re-checking (docs/roadmap-format.md).
  bool trustsRoadmap() const { return trustEdges_; }

 private:
  friend class RoadmapQuery;
  enum class EdgeState : char { Unknown, Valid, Invalid };
  // Valid links from `pose` to its nearest roadmap vertices (vertex, cost), nearest first; for
  // grow and addVertex (a query links lazily instead).
  std::vector<std::pair<int, double>> links(const sim::Pose& pose, int k,
                                            const ompl::base::PlannerTerminationCondition& ptc) const;
  void stampGeometry();
  EdgeState& edgeState(int a, int b);
  // Motion check for ends known valid (the start and goal, checked first; roadmap vertices).
  bool interiorValid(const sim::Pose& a, const sim::Pose& b) const;
  // Trusted roadmaps: always; otherwise each vertex is checked once in this world.
  bool vertexValid(int v);
  // The RunPlanner loop shared by grow and the query-time growth: draws samples until vertices
  // s and g share a component (or `enough` samples were kept once they do) or `ptc` fires; a
  // valid sample is linked to at most one vertex per component among its nearest, and kept only
  // if it links two or more components or none (visibility rule). Returns the samples drawn.
  template <class Sampler>
  int sampleUntilJoined(int s, int g, Sampler&& sampler, int enough, const ompl::base::PlannerTerminationCondition& ptc,
                        int* kept);
  // Adds an edge validated in this world (trusted from now on, whatever the roadmap's key says).
  void addCheckedEdge(int a, int b);
  int addCheckedVertex(const sim::Pose& p);
  // The query-time growth: on the query's own copy of the roadmap.
  bool growForQuery(const sim::Pose& start, const sim::Pose& goal, const RoadmapQuery& search, int round,
                    const ompl::base::PlannerTerminationCondition& ptc, RingQueryResult& res);
  sim::Pose sampleForQuery(const sim::Pose& start, const sim::Pose& goal, int index);
  std::vector<sim::Pose> withoutRepeats(std::vector<sim::Pose> waypoints) const;
  std::vector<sim::Pose> shortcut(std::vector<sim::Pose> path, const ompl::base::PlannerTerminationCondition& ptc);
  std::vector<sim::Pose> densify(const std::vector<sim::Pose>& waypoints) const;
  sim::Pose sampleNear(const sim::Pose& centre, double sigma);
  sim::Pose sampleUniform();

  std::shared_ptr<const RingWorld> world_;
  std::shared_ptr<Roadmap> roadmap_;
  std::shared_ptr<Roadmap> grown_;  // the query's copy, once it grew (roadmap_ then points here)
  int growStart_ = -1, growGoal_ = -1;  // the ends' vertices in grown_ during a query
  RingPlannerParams params_;
  std::mt19937_64 rng_;
  std::vector<std::vector<std::pair<int, EdgeState>>> edgeStates_;  // per vertex, lazily filled
  std::vector<EdgeState> vertexStates_;  // untrusted roadmaps only, lazily filled
  // Roadmap edges are trusted without re-checking only on the geometry they were grown on and
  // with no extra obstacles; otherwise each is checked once, when a search first uses it.
  bool trustEdges_ = false;
  std::unique_ptr<CardLayout> layout_;  // for the chord samplers; built on the first growth
  bool layoutTried_ = false;
};

}  // namespace tangle::planner
