#pragma once
// Level 1: ring queries through the persistent roadmap, and Algorithm 1 (GrowRoadmap).
#include <ompl/base/PlannerTerminationCondition.h>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "planner/object/ring_space.hpp"
#include "planner/object/roadmap.hpp"

namespace tangle::planner {

struct RingQueryResult {
  bool solved = false;
  std::string failure;              // why not, when !solved
  std::vector<sim::Pose> waypoints; // card frame, after shortcutting (roadmap vertices + ends)
  std::vector<sim::Pose> path;      // card frame, densified (params.densifyStep / densifyAngle)
  double seconds = 0;
  int roadmapPathEdges = 0;         // edges of the A* route (links included) before shortcutting
  int edgesInvalidated = 0;         // roadmap edges found blocked in this world (lazy check)
  long collisionChecks = 0;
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

  const RingPlannerParams& params() const { return params_; }
  const Roadmap& roadmap() const { return *roadmap_; }

  // Connects start and goal through the roadmap (A* with lazy edge validation in this world),
  // shortcuts and densifies. Honours `ptc`; on failure says why.
  RingQueryResult query(const sim::Pose& start, const sim::Pose& goal,
                        const ompl::base::PlannerTerminationCondition& ptc);

  // Algorithm 1: one human-chosen start/goal pair.
  GrowReport grow(const sim::Pose& start, const sim::Pose& goal,
                  const ompl::base::PlannerTerminationCondition& ptc);

  // Adds one vertex, linked to its k nearest vertices by valid motions. Throws InputError-free
  // std::invalid_argument when the pose itself collides (caller reports it).
  int addVertex(const sim::Pose& pose, int* linked = nullptr);

  bool motionValid(const sim::Pose& a, const sim::Pose& b) const;

 private:
  enum class EdgeState : char { Unknown, Valid, Invalid };
  // Valid links from `pose` to its nearest roadmap vertices (vertex, cost), nearest first; for
  // grow and addVertex (a query links lazily instead).
  std::vector<std::pair<int, double>> links(const sim::Pose& pose, int k,
                                            const ompl::base::PlannerTerminationCondition& ptc) const;
  void stampGeometry();
  // What a roadmap's edges were validated against: geometry, clearance and resolution.
  std::string validationKey() const;
  EdgeState& edgeState(int a, int b);
  // Motion check for ends known valid (the start and goal, checked first; roadmap vertices).
  bool interiorValid(const sim::Pose& a, const sim::Pose& b) const;
  // Trusted roadmaps: always; otherwise each vertex is checked once in this world.
  bool vertexValid(int v);
  std::vector<sim::Pose> withoutRepeats(std::vector<sim::Pose> waypoints) const;
  std::vector<sim::Pose> shortcut(std::vector<sim::Pose> path, const ompl::base::PlannerTerminationCondition& ptc);
  std::vector<sim::Pose> densify(const std::vector<sim::Pose>& waypoints) const;
  sim::Pose sampleNear(const sim::Pose& centre, double sigma);
  sim::Pose sampleUniform();

  std::shared_ptr<const RingWorld> world_;
  std::shared_ptr<Roadmap> roadmap_;
  RingPlannerParams params_;
  std::mt19937_64 rng_;
  std::vector<std::vector<std::pair<int, EdgeState>>> edgeStates_;  // per vertex, lazily filled
  std::vector<EdgeState> vertexStates_;  // untrusted roadmaps only, lazily filled
  // Roadmap edges are trusted without re-checking only on the geometry they were grown on and
  // with no extra obstacles; otherwise each is checked once, when a search first uses it.
  bool trustEdges_ = false;
};

}  // namespace tangle::planner
