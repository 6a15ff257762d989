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

// Re-checks a densified card-frame ring path without the planner's motion checks: its ends are
// `start` and `goal`, consecutive poses are at most `step` of ring travel and `angle` apart, and
// every pose and 7 points between each pair are collision-free (zero clearance, a plain
// sim::CollisionChecker on the world's model); the ends have the problem's topology. Returns ""
// or what is wrong.
std::string ringPathProblem(const RingWorld& world, Problem problem, const sim::Pose& start, const sim::Pose& goal,
                            const std::vector<sim::Pose>& path, double step = 0.001, double angle = 0.01);

}  // namespace tangle::planner
