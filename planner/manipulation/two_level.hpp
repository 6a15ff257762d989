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
  double tSetup = 0;  // loading the scenario's models and roadmap (included in tTotal)
};

SolveResult solveTwoLevel(const Scenario& s, const SolveOptions& o);

// Replanning (docs/robustness.md): where execution stands when the plan is abandoned.
struct ResumeState {
  std::vector<double> qpos;     // full qpos of the scene model (arms, fingers, the ring's free joint)
  std::string holder = "none";  // none | right | left | both
  std::string primary;          // when holder == both: the arm that keeps the ring (right | left)
  int grasp[2] = {-1, -1};      // grasp id held by the right / left gripper (-1: none)
};

// Level 1 from the ring's pose in `st.qpos` (world, converted to the card frame of s.cardPose)
// to s.ringGoal, then level 2 from `st` instead of the start: a holder keeps its grasp, dragging
// the ring with its ACTUAL gripper-to-ring transform (after a slip it differs from the grasp's
// nominal one); hand-offs use nominal grasps. With holder == both the other arm lets go first;
// with none the first grasp is planned from the arms' current configurations. The result's
// samples start at t = 0 at st (same format as solveTwoLevel). s.ringStart is ignored.
SolveResult solveFromState(const Scenario& s, const ResumeState& st, const SolveOptions& o);

}  // namespace tangle::planner
