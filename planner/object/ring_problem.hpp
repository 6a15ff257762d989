#pragma once
// From a scenario to a level-1 world and answer: the object-only model with the scenario's card
// pose and obstacles, its topology check, and the ring path in the world frame.
#include <memory>

#include "planner/object/ring_planner.hpp"
#include "planner/scenario.hpp"

namespace tangle::planner {

std::shared_ptr<RingWorld> makeRingWorld(const Scenario& s);

// Throws InputError(scenario, "ring.start"/"ring.goal", ...) when a pose collides or the start
// and goal do not have the linking numbers the problem is about.
void checkScenarioPoses(const Scenario& s, const RingWorld& world);

// Expected linking numbers (hole_a, hole_b) of the problem at start and goal, given the start's.
bool topologyMatches(Problem p, const std::array<int, 2>& start, const std::array<int, 2>& goal,
                     std::string* why);

}  // namespace tangle::planner
