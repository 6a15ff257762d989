#pragma once
// The paper's two-level planner: level 1 plans the ring through the roadmap, level 2 makes the
// arms drag it along, choosing grasps greedily (longest hold first), handing the ring between the
// grippers and backtracking at dead ends.
#include <cstdint>
#include <string>
#include <vector>

#include "planner/scenario.hpp"
#include "sim/pose.hpp"

namespace tangle::planner {

enum class Strategy { Lazy, Eager };

struct SolveOptions {
  Strategy strategy = Strategy::Lazy;
  std::uint64_t seed = 1;
  double timeLimit = -1;         // s for the whole solve; <= 0: the scenario's
  std::string savedSceneXml;     // where to write the compiled model ("" = nowhere)
};

struct PlanSample {
  double t = 0;
  std::vector<double> q;         // in the order of SolveResult::joints
  sim::Pose ring;                // world
  std::string holder;            // none | right | left | both
  std::string phase;             // approach | grasp | ring | handoff | release | retreat | rest
};

struct PlanEvent {
  double t = 0;
  std::string type;              // grasp | release
  std::string arm;               // right | left
  int grasp = -1;
  std::string graspName;
};

struct SolveResult {
  bool success = false;
  std::string failure, failedPhase;
  std::vector<std::string> joints;
  std::vector<PlanSample> samples;
  std::vector<PlanEvent> events;
  sim::Pose startRing, goalRing;
  int graspSwitches = 0, armPlanningCalls = 0, graspsEvaluated = 0, backtracks = 0;
  double tTotal = 0, tRing = 0, tGraspSearch = 0, tArmPlanning = 0, tSimplify = 0;
};

SolveResult solveTwoLevel(const Scenario& s, const SolveOptions& o);

}  // namespace tangle::planner
