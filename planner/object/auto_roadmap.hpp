#pragma once
// A roadmap made from the geometry alone (`tangle roadmap auto`): the doors of the puzzle found
// in the card plane with chord poses (chord_pose.hpp), lifted to ring poses at every spin and
// both linking signs, checked in MuJoCo, joined to free space around the card and linked into one
// component with GrowRoadmap (RingPlanner::grow). docs/ring-planner.md ("The automatic roadmap").
#include <ompl/base/PlannerTerminationCondition.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planner/object/ring_planner.hpp"

namespace tangle::planner {

// Tuning constants of the build, in one place.
struct AutoRoadmapOptions {
  std::uint64_t seed = 1;
  // Chord poses drawn for the plane roadmap (a visibility roadmap in the plane: a pose is kept
  // only if it sees no kept pose or joins two components). Half are drawn with P1 in a hole.
  int planeSamples = 40000;
  int planeNeighbours = 12;         // nearest kept poses a sample is tested against, per layer
  double maxPlaneEdge = 0.20;       // longest plane edge (crossing travel |dc| + R |dtheta|, m)
  // Chord poses drawn per hook site and kept whatever the visibility rule says, so that random
  // hooked poses find a roadmap vertex near them (linked to all they see).
  int siteCoverage = 10;
  // Chord poses beside the card's outline with nothing between their crossings, kept whatever
  // they see: from them the ring leaves the card plane along its normal (to both sides).
  int exitCoverage = 16;
  // Spins of the gap each hooked chord pose is lifted at, evenly around the ring (0 and pi, the
  // gap at a crossing, always among them; a multiple of 4): a hooked ring spins freely about its
  // axis. 4 (every 90 deg) covered random hooked starts as well as 6 or 8 in bench_ring
  // --families, with roadmaps of 716 / 996 / 1275 vertices and faster covered queries.
  int spins = 4;
  int freePoses = 96;               // free ring poses around the card (front, behind, above, beside)
  int growIterations = 3000;        // samples per GrowRoadmap pair joining two components
  int growRounds = 3;               // passes over the remaining components
};

struct AutoRoadmapReport {
  std::vector<std::string> sites;   // the hook sites found (HookSite::name)
  int doors = 0;                    // canonical doors found (AutoBuilder: one per site crossing)
  int planeSamples = 0, planeNodes = 0, planeEdges = 0;
  int liftedVertices = 0, liftedEdges = 0;     // kept after the MuJoCo check
  int rejectedVertices = 0, rejectedEdges = 0;  // plane-valid but refused by MuJoCo
  int freeVertices = 0, exitVertices = 0;
  int growPairs = 0, growConnected = 0, droppedVertices = 0;
  int vertices = 0, edges = 0, components = 0;
  bool connected = false;          // one component (after dropping what could not be joined)
  double seconds = 0;
  std::vector<std::pair<std::string, double>> stages;  // wall seconds per stage
  std::string message;
};

// Builds into `out` (which must be empty). Honours `ptc` (a stopped build says so and keeps what
// it has, never a half-checked edge). Deterministic for a seed when it finishes: every stage is
// bounded by counts, and every random choice comes from one generator seeded with options.seed.
AutoRoadmapReport buildAutoRoadmap(std::shared_ptr<const RingWorld> world, const RingPlannerParams& params,
                                   const AutoRoadmapOptions& options,
                                   const ompl::base::PlannerTerminationCondition& ptc, Roadmap& out);

}  // namespace tangle::planner
