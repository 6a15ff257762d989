#pragma once
// The plan: what level 2 produces, plan.json holds (docs/plan-format.md), the executor plays and
// the replanner splices. This is its only in-memory form and the only module that reads, checks
// and writes plan.json.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "plan/holding.hpp"
#include "plan/vocabulary.hpp"
#include "sim/pose.hpp"

namespace tangle::plan {

// The contract's step bounds between consecutive samples (docs/plan-format.md). The arm planner
// and the IK follower keep to them when they densify; the checker below holds plans to them.
inline constexpr double kMaxJointStep = 0.02;      // rad, any joint
inline constexpr double kMaxRingStep = 0.002;      // m, the ring's centre
inline constexpr double kMaxRingAngleStep = 0.02;  // rad, the ring's orientation

// The 22 joints a plan may list: 14 arm joints (right then left, shoulder_pan ... wrist_roll),
// then per arm the 4 finger joints, in the documented order.
const std::vector<std::string>& planJointNames();

struct Sample {
  double t = 0;
  std::vector<double> q;  // one value per Plan::joints
  sim::Pose ring;         // world
  Holder holder = Holder::None;
  Phase phase = Phase::Approach;
};

struct Event {
  double t = 0;
  EventType type = EventType::Grasp;
  Arm arm = Arm::Right;
  int grasp = 0;           // 0..23
  std::string graspName;   // may be empty
};

// A resting end (docs/physics.md, "Supports"). "lift": the stretch of samples from the start on
// which the ring goes from where physics settled it to the free pose level 1 plans from, and
// may touch its support. "drop": the plan ends at the free pose above the settled goal, where
// the last release lets physics put the ring down (from = to = the last sample; no contact).
struct SupportContact {
  std::string segment;       // "lift" or "drop"
  std::string support;       // the support body the ring rests on ("card", "table")
  int from = 0, to = 0;      // sample indices, inclusive
  double maxDepth = 0;       // m: ring-support contact allowed there up to this depth
  sim::Pose settled, free;   // world: where physics put the ring, and the pose planned from / to
};
// The deepest ring-support contact a plan may declare (the executor's penetration bound).
inline constexpr double kMaxSupportDepth = 0.001;

struct Plan {
  std::string path;        // file it was read from ("" when built in memory)
  int version = 1;
  std::string model = "scene.xml";  // relative to the plan's folder
  // Provenance, not interpreted: the scenario file, the problem's name, the planner's strategy.
  std::string scenario, problem, strategy;
  std::int64_t seed = 0;
  std::vector<std::string> joints;
  sim::Pose startRing, goalRing;
  Support startSupport = Support::Fixture, goalSupport = Support::Fixture;
  std::vector<Sample> samples;
  std::vector<Event> events;
  int graspSwitches = 0;
  std::vector<SupportContact> supportContacts;  // empty for fixture ends

  double duration() const { return samples.empty() ? 0.0 : samples.back().t; }
  // Where the ring should be at rest after the plan: the settled goal of a "drop", else goalRing.
  const sim::Pose& restingGoal() const;
  int jointIndex(const std::string& name) const;  // -1 if not listed
};

struct CheckOptions {
  // Contract: between consecutive samples no joint moves more than kMaxJointStep and the ring
  // no more than kMaxRingStep / kMaxRingAngleStep. Checked with `stepSlack` relative slack
  // (rounding in writers).
  bool checkSteps = true;
  double maxJointStep = kMaxJointStep, maxRingStep = kMaxRingStep, maxRingAngleStep = kMaxRingAngleStep;
  double stepSlack = 0.1;
  // samples[0].ring must match start_ring and the last sample's ring goal_ring this closely.
  double endpointPosTol = 1e-3, endpointAngleTol = 1e-2;
  // The holding state before the first event. A plan starts unheld; a replanned plan starts
  // where the execution stood (the grasps held then), and its events go on from there.
  Hold initial;
};

// Parses and validates. Every problem is InputError(where, field, reason) with field a JSON
// path such as "samples[12].q" or "events[3].t".
Plan parsePlan(const nlohmann::json& j, const std::string& where, const CheckOptions& o = {});
Plan readPlan(const std::string& path, const CheckOptions& o = {});
// Re-checks an in-memory plan (the same rules as parsePlan).
void validatePlan(const Plan& p, const std::string& where, const CheckOptions& o = {});

nlohmann::json planToJson(const Plan& p);
// plan.json, written atomically (a reader never sees half a plan).
void writePlan(const std::string& path, const Plan& p);

}  // namespace tangle::plan
