#pragma once
// The paper's two-level planner: level 1 plans the ring through the roadmap, level 2 makes the
// arms drag it along, choosing grasps greedily (longest hold first), handing the ring between the
// grippers and backtracking at dead ends. Its output is a plan::Plan and a plan::SolveReport.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plan/holding.hpp"
#include "plan/plan.hpp"
#include "plan/report.hpp"
#include "planner/manipulation/solve_context.hpp"
#include "planner/manipulation/tuning.hpp"
#include "planner/scenario.hpp"
#include "sim/pose.hpp"

namespace tangle::planner {

using plan::Strategy;

struct SolveOptions {
  Strategy strategy = Strategy::Lazy;
  std::uint64_t seed = 1;
  double timeLimit = -1;         // s for the whole solve; <= 0: the scenario's
  std::string savedSceneXml;     // where to write the compiled model ("" = nowhere)
  // Level 2's threads (docs/manipulation.md, "Threads"); 1 runs everything on the calling
  // thread. Only the timing depends on it, never the plan.
  int threads = tuning::kWorkers;
};

struct SolveResult {
  plan::SolveReport report;      // success, failure and where, times and counts (report.json)
  plan::Plan plan;               // the plan, when report.success (plan.json)
  // The solve's compiled models and roadmap, for replanning this plan (makeReplanner).
  std::shared_ptr<SolveContext> context;

  bool success() const { return report.success; }
};

// Level 1 from the scenario's start, level 2 from the robot at rest and the ring on its support.
SolveResult solveTwoLevel(const Scenario& s, const SolveOptions& o);

// Replanning (docs/robustness.md): where execution stands when the plan is abandoned.
struct ResumeState {
  std::vector<double> qpos;     // full qpos of the scene model (arms, fingers, the ring's free joint)
  plan::Hold hold;              // who holds the ring with which grasp; with both, `primary` keeps it
};

// Level 1 from the ring's pose in `st.qpos` (world, converted to the frame of the card at `card`)
// to the scenario's goal, then level 2 from `st` instead of the start: a holder keeps its grasp,
// dragging the ring with its ACTUAL gripper-to-ring transform (after a slip it differs from the
// grasp's nominal one); hand-offs use nominal grasps. With holder == both the other arm lets go
// first; with none the first grasp is planned from the arms' current configurations. The plan's
// samples start at t = 0 at st; its holding sequence starts at st.hold (plan::CheckOptions::initial).
// The worlds come from `ctx` (compiled once, the card moved in copies).
SolveResult solveFromState(SolveContext& ctx, const sim::Pose& card, const ResumeState& st, const SolveOptions& o);

}  // namespace tangle::planner
