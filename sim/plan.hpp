#pragma once
// plan.json (docs/plan-format.md) read into memory and checked against the contract. The reader
// knows nothing about the planner; the executor (sim/executor.hpp) plays what it returns.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/pose.hpp"

namespace tangle::sim {

enum class Holder { None, Right, Left, Both };
enum class Arm { Right, Left };
enum class EventType { Grasp, Release };
enum class RingSupport { Fixture, Resting };

std::string holderName(Holder h);
std::string armName(Arm a);
std::string eventTypeName(EventType e);
std::string supportName(RingSupport s);
bool holds(Holder h, Arm a);

// The phases docs/plan-format.md names (any other value is rejected).
const std::vector<std::string>& planPhases();
// The 22 joints a plan may list: 14 arm joints (right then left, shoulder_pan ... wrist_roll),
// then per arm the 4 finger joints, in the documented order.
const std::vector<std::string>& planJointNames();

struct PlanSample {
  double t = 0;
  std::vector<double> q;  // one value per Plan::joints
  Pose ring;              // world
  Holder holder = Holder::None;
  std::string phase;
};

struct PlanEvent {
  double t = 0;
  EventType type = EventType::Grasp;
  Arm arm = Arm::Right;
  int grasp = 0;           // 0..23
  std::string graspName;   // may be empty
};

struct Plan {
  std::string path;        // file it was read from ("" when built in memory)
  int version = 1;
  std::string model = "scene.xml";  // relative to the plan's folder
  std::string scenario, problem, strategy;
  std::int64_t seed = 0;
  std::vector<std::string> joints;
  Pose startRing, goalRing;
  RingSupport startSupport = RingSupport::Fixture, goalSupport = RingSupport::Fixture;
  std::vector<PlanSample> samples;
  std::vector<PlanEvent> events;
  int graspSwitches = 0;

  double duration() const { return samples.empty() ? 0.0 : samples.back().t; }
  int jointIndex(const std::string& name) const;  // -1 if not listed
};

struct PlanCheckOptions {
  // Contract: between consecutive samples no joint moves more than 0.02 rad and the ring no
  // more than 2 mm / 0.02 rad. Checked with `stepSlack` relative slack (rounding in writers).
  bool checkSteps = true;
  double maxJointStep = 0.02, maxRingStep = 0.002, maxRingAngleStep = 0.02;
  double stepSlack = 0.1;
  // samples[0].ring must match start_ring and the last sample's ring goal_ring this closely.
  double endpointPosTol = 1e-3, endpointAngleTol = 1e-2;
};

// Parses and validates. Every problem is InputError(where, field, reason) with field a JSON
// path such as "samples[12].q" or "events[3].t".
Plan parsePlan(const nlohmann::json& j, const std::string& where, const PlanCheckOptions& o = {});
Plan readPlan(const std::string& path, const PlanCheckOptions& o = {});
// Re-checks an in-memory plan (the same rules as parsePlan).
void validatePlan(const Plan& p, const std::string& where, const PlanCheckOptions& o = {});

nlohmann::json planToJson(const Plan& p);
void writePlan(const std::string& path, const Plan& p);

}  // namespace tangle::sim
