#pragma once
// Single-query OMPL planners run from scratch (no roadmap) on one ring query, to measure what
// the paper claims: they fail in the ring's narrow passages. Same space, validity and motion
// validator as our planner (makeRingSpaceInformation), card frame. Results: docs/baselines.md.
//
// Seeding. OMPL's global seed (ompl::RNG::setSeed) takes effect only before the first OMPL RNG
// exists, so it is set ONCE per process, from the first run's seed (seedOmplOnce). Per run we
// also seed, from the run's own seed, every state sampler OMPL allocates on the ring space (the
// R^3 and SO(3) component samplers, which every planner and valid-state sampler draws through),
// so the samples of a run depend on its seed. Planner-internal generators (e.g. PRM's random
// walk, KPIECE1's goal bias) still draw from the global sequence: a run is reproducible given
// the same sequence of seeds and runs in one process (the same command line) — and, for the
// multi-threaded PRM and any run cut by the time limit, only up to timing.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planner/object/ring_space.hpp"

namespace tangle::planner {

const std::vector<std::string>& baselinePlanners();  // RRTConnect PRM LazyPRM BITstar KPIECE1
const std::vector<std::string>& baselineSamplers();  // uniform bridge obstacle

struct BaselineOptions {
  std::string planner = "RRTConnect";
  std::string sampler = "uniform";  // valid-state sampler (of these five, only PRM asks for one)
  double timeLimit = 30;            // s of wall clock, planner construction + setup + solve
  std::uint64_t seed = 1;
  RingPlannerParams params;         // resolution and bounds (the rest is roadmap-only)
};

struct BaselineRun {
  std::string planner, sampler;
  std::uint64_t seed = 0;
  bool solved = false;    // exact solution, re-checked edge by edge, returned within the limit
  bool exact = false;     // OMPL reported an exact solution
  bool verified = false;  // ... and every path edge passed checkRingMotion (ends = start/goal)
  bool overran = false;   // solve returned later than the limit (+ 50 ms); never counts as solved
  double seconds = 0;     // real elapsed wall time
  double cpuSeconds = 0;  // CPU time of the whole process over the same span (all threads): on a
                          // loaded machine it shows how much of the wall-clock limit was compute
  std::string status;     // OMPL's status, or why the path was rejected
  std::vector<sim::Pose> path;  // card frame, as the planner returned it (when exact)
  long collisionChecks = 0;
  int validSamplersAllocated = 0;  // 0: the planner never used the valid-state sampler
};

// One query from scratch. Throws std::invalid_argument for an unknown planner or sampler name.
// The planner gets a wall-clock termination condition; in addition, past the limit the motion
// validator answers "invalid" at once, so a planner that ignores its condition in an inner loop
// of edge checks (LazyPRM's path repair) still stops promptly. States are never cut off (that
// would hang BIT*'s sampling loop); a planner that overruns anyway is measured and reported
// (`overran`), and its late solution does not count.
BaselineRun runBaseline(std::shared_ptr<const RingWorld> world, const sim::Pose& start, const sim::Pose& goal,
                        const BaselineOptions& options);

// Sets ompl::RNG::setSeed the first time it is called in this process (call it before any OMPL
// object that samples exists); returns the seed in force. Later calls change nothing.
std::uint32_t seedOmplOnce(std::uint64_t seed);

struct RunSummary {
  int runs = 0, successes = 0;
  double successRate = 0;
  double medianSuccessSeconds = -1;  // -1: no success
  double medianSeconds = -1;         // all runs (failures at their elapsed time)
};
RunSummary summarize(const std::vector<double>& seconds, const std::vector<bool>& solved);
double median(std::vector<double> v);  // -1 for an empty list

}  // namespace tangle::planner
