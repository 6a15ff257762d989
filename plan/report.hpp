#pragma once
// report.json (docs/plan-format.md): what a solve did and how long each part took. Written by
// `tangle solve`, read by the benchmark; this is the only module that does either.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "plan/vocabulary.hpp"

namespace tangle::plan {

// Seconds of the solve's own clock; `setup` (loading models and roadmap) is part of `total`.
// `recheck` is not: after the solve, every sample of the plan checked once more with the
// collision checker (samples x check cost), so total / recheck compares machines (0: not measured).
struct SolveTimes {
  double total = 0, ringPlanning = 0, graspSearch = 0, armPlanning = 0, simplification = 0, setup = 0;
  double recheck = 0;
};

struct SolveReport {
  bool success = false;
  std::string failure;                        // why not, when !success
  FailedPhase failedPhase = FailedPhase::None;
  std::string scenario, problem;              // the scenario file, the problem's name
  std::uint64_t seed = 1;
  Strategy strategy = Strategy::Lazy;
  GraspSet graspSet = GraspSet::Paper;        // the grasp set level 2 used ("grasp_set")
  SolveTimes time;
  int armPlanningCalls = 0, graspSwitches = 0, graspsEvaluated = 0, backtracks = 0;
  long long samples = 0;
  double motionSeconds = 0;                   // the plan's duration
  // Resting ends (docs/physics.md, "Supports"): the settle and the lift / set-down of each, as
  // written ({"start": {...}, "goal": {...}}); null for fixture ends (not written).
  nlohmann::json supports;
};

// report.json's "time" object (also a benchmark run's in results.json), and back.
nlohmann::json timesToJson(const SolveTimes& t);
SolveTimes parseTimes(const nlohmann::json& j, const std::string& where, const std::string& field);

// The solve's counters (arm_planning_calls ... motion_seconds), flat in report.json and in a
// benchmark run of results.json: added to `j`, and read back naming fields `prefix` + key.
void addCounts(nlohmann::json& j, const SolveReport& r);
void parseCounts(const nlohmann::json& j, SolveReport& r, const std::string& where, const std::string& prefix);

nlohmann::json reportToJson(const SolveReport& r);
// Every problem is InputError(where, field, reason).
SolveReport parseReport(const nlohmann::json& j, const std::string& where);
SolveReport readReport(const std::string& path);
void writeReport(const std::string& path, const SolveReport& r);  // atomically

}  // namespace tangle::plan
