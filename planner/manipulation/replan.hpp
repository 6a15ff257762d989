#pragma once
// Replanning after a disturbance (docs/robustness.md): the executor (exec/executor.hpp) abandons
// its plan and asks for a new one from where execution stands; the roadmap makes that cheap
// (paper, sections III-A and V). Level 1 runs from the ring's current pose in the current card's
// frame, level 2 from the current grasp (solveFromState).
#include <memory>

#include "exec/replanning.hpp"
#include "planner/manipulation/solve_context.hpp"
#include "planner/manipulation/two_level.hpp"

namespace tangle::planner {

// The executor's replanning callback for the plan a solve made: the solve's own models and
// roadmap (SolveResult::context; nothing is compiled or read again) with the card where it now
// is (obstacles stay where they were in the world), solved from the executor's state with `o`
// (o.timeLimit bounds each replan; o.savedSceneXml is ignored). The new plan is checked against
// the plan contract, from the execution's holding state on, before it is returned.
exec::Replanner makeReplanner(std::shared_ptr<SolveContext> context, const SolveOptions& o);

}  // namespace tangle::planner
