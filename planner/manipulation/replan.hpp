#pragma once
// Replanning after a disturbance (docs/robustness.md): the executor (sim/executor.hpp) abandons
// its plan and asks for a new one from where execution stands; the roadmap makes that cheap
// (paper, sections III-A and V). Level 1 runs from the ring's current pose in the current card's
// frame, level 2 from the current grasp (solveFromState).
#include <cstdint>
#include <string>

#include "planner/manipulation/two_level.hpp"
#include "planner/scenario.hpp"
#include "sim/executor.hpp"
#include "sim/plan.hpp"

namespace tangle::planner {

// A solver result in plan.json's in-memory form (what cmd_solve writes, as a sim::Plan).
sim::Plan toPlan(const SolveResult& r, const Scenario& s, const std::string& strategy, std::uint64_t seed);

// The executor's replanning callback for scenario `s`: the scenario with the card where it now
// is (obstacles stay where they were in the world), solved from the executor's state with `o`
// (o.timeLimit bounds each replan; o.savedSceneXml is ignored). The new plan is checked against
// the plan contract before it is returned.
sim::Replanner makeReplanner(const Scenario& s, const SolveOptions& o);

}  // namespace tangle::planner
