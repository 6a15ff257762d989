#include "plan/report.hpp"

#include "plan/json_io.hpp"
#include "sim/error.hpp"

namespace tangle::plan {

using nlohmann::json;

json timesToJson(const SolveTimes& t) {
  return {{"total", t.total},
          {"ring_planning", t.ringPlanning},
          {"grasp_search", t.graspSearch},
          {"arm_planning", t.armPlanning},
          {"simplification", t.simplification},
          {"setup", t.setup},
          {"recheck", t.recheck}};
}

SolveTimes parseTimes(const json& t, const std::string& where, const std::string& field) {
  const auto seconds = [&](const std::string& key) {
    const std::string at = field + "." + key;
    return json_io::number(json_io::member(t, key, where, at), where, at);
  };
  SolveTimes r{seconds("total"),        seconds("ring_planning"),  seconds("grasp_search"),
               seconds("arm_planning"), seconds("simplification"), seconds("setup")};
  if (t.is_object() && t.contains("recheck")) r.recheck = seconds("recheck");  // optional: older reports lack it
  return r;
}

void addCounts(json& j, const SolveReport& r) {
  j["arm_planning_calls"] = r.armPlanningCalls;
  j["grasp_switches"] = r.graspSwitches;
  j["grasps_evaluated"] = r.graspsEvaluated;
  j["backtracks"] = r.backtracks;
  j["samples"] = r.samples;
  j["motion_seconds"] = r.motionSeconds;
}

void parseCounts(const json& j, SolveReport& r, const std::string& where, const std::string& prefix) {
  using namespace json_io;
  const auto count = [&](const std::string& key) {
    const std::int64_t v = integer(member(j, key, where, prefix + key), where, prefix + key);
    if (v < 0 || v > (std::int64_t{1} << 40)) throw InputError(where, prefix + key, "out of range");
    return v;
  };
  r.armPlanningCalls = static_cast<int>(count("arm_planning_calls"));
  r.graspSwitches = static_cast<int>(count("grasp_switches"));
  r.graspsEvaluated = static_cast<int>(count("grasps_evaluated"));
  r.backtracks = static_cast<int>(count("backtracks"));
  r.samples = count("samples");
  r.motionSeconds = number(member(j, "motion_seconds", where, prefix + "motion_seconds"), where, prefix + "motion_seconds");
}

json reportToJson(const SolveReport& r) {
  json j = {{"success", r.success},
          {"failure", r.failure},
          {"failed_phase", name(r.failedPhase)},
          {"scenario", r.scenario},
          {"problem", r.problem},
          {"seed", r.seed},
          {"strategy", name(r.strategy)},
          {"grasp_set", name(r.graspSet)},
          {"time", timesToJson(r.time)}};
  addCounts(j, r);
  if (!r.supports.is_null()) j["supports"] = r.supports;
  return j;
}

SolveReport parseReport(const json& j, const std::string& where) {
  using namespace json_io;
  if (!j.is_object()) throw InputError(where, "", std::string("expected a JSON object, got ") + j.type_name());
  const auto field = [&](const json& obj, const std::string& key, const std::string& path) -> const json& {
    return member(obj, key, where, path);
  };
  SolveReport r;
  r.success = boolean(field(j, "success", "success"), where, "success");
  r.failure = string(field(j, "failure", "failure"), where, "failure");
  r.failedPhase = parseName<FailedPhase>(string(field(j, "failed_phase", "failed_phase"), where, "failed_phase"),
                                         where, "failed_phase");
  if (r.success != (r.failedPhase == FailedPhase::None))
    throw InputError(where, "failed_phase", r.success ? "set although the solve succeeded" : "missing for a failed solve");
  r.scenario = string(field(j, "scenario", "scenario"), where, "scenario");
  r.problem = string(field(j, "problem", "problem"), where, "problem");
  const std::int64_t seed = integer(field(j, "seed", "seed"), where, "seed");
  if (seed < 1) throw InputError(where, "seed", "must be a positive integer");
  r.seed = static_cast<std::uint64_t>(seed);
  r.strategy = parseName<Strategy>(string(field(j, "strategy", "strategy"), where, "strategy"), where, "strategy");
  if (j.contains("grasp_set"))  // (older reports: the paper's)
    r.graspSet = parseName<GraspSet>(string(j["grasp_set"], where, "grasp_set"), where, "grasp_set");
  r.time = parseTimes(field(j, "time", "time"), where, "time");
  parseCounts(j, r, where, "");
  if (j.contains("supports")) {
    if (!j["supports"].is_object()) throw InputError(where, "supports", std::string("expected an object, got ") + j["supports"].type_name());
    r.supports = j["supports"];
  }
  return r;
}

SolveReport readReport(const std::string& path) { return parseReport(json_io::readFile(path, "the report"), path); }

void writeReport(const std::string& path, const SolveReport& r) { json_io::writeFile(path, reportToJson(r)); }

}  // namespace tangle::plan
