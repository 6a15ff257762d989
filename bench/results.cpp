#include "bench/results.hpp"

#include <algorithm>
#include <filesystem>

#include "plan/json_io.hpp"
#include "sim/error.hpp"

namespace tangle::bench {

namespace fs = std::filesystem;
using nlohmann::json;
namespace jio = plan::json_io;

json scenarioToJson(const ScenarioEntry& s) {
  return {{"key", s.key},           {"name", s.name},       {"family", s.family}, {"file", s.path},
          {"sha256", s.sha256},     {"builtin", s.builtin}, {"time_limit", s.timeLimit}};
}

std::vector<std::string> strategiesOf(const Options& o) {
  if (o.strategy == "both") return {"lazy", "eager"};
  return {o.strategy};
}

std::vector<std::string> graspModesOf(const Options& o) {
  std::vector<std::string> modes;
  std::size_t pos = 0;
  while (pos <= o.grasp.size()) {
    const std::size_t comma = std::min(o.grasp.find(',', pos), o.grasp.size());
    const std::string mode = o.grasp.substr(pos, comma - pos);
    if (!mode.empty() && std::find(modes.begin(), modes.end(), mode) == modes.end()) modes.push_back(mode);
    pos = comma + 1;
  }
  return modes;
}

json Machine::toJson() const {
  return {{"cpu", cpu},       {"cores", cores},   {"hostname", hostname}, {"mujoco", mujoco},
          {"ompl", ompl},     {"git_commit", commit}, {"git_dirty", dirty}, {"date", date},
          {"loadavg_start", loadStart}, {"loadavg_end", loadEnd}};
}

Machine Machine::fromJson(const json& j) {
  Machine m;
  m.cpu = j.value("cpu", m.cpu);
  m.cores = j.value("cores", 0u);
  m.hostname = j.value("hostname", m.hostname);
  m.mujoco = j.value("mujoco", std::string());
  m.ompl = j.value("ompl", std::string());
  m.commit = j.value("git_commit", m.commit);
  m.dirty = j.value("git_dirty", false);
  m.date = j.value("date", std::string());
  m.loadStart = j.value("loadavg_start", std::string());
  m.loadEnd = j.value("loadavg_end", std::string());
  return m;
}

std::string Machine::line() const {
  return "Machine: " + cpu + " (" + std::to_string(cores) + " logical cores), host " + hostname + "; MuJoCo " + mujoco +
         ", OMPL " + ompl + "; tangle " + commit + (dirty ? " (uncommitted changes)" : "") + "; " + date +
         "; load average (1/5/15 min) " + loadStart + " at the start, " + loadEnd + " at the end";
}

json runToJson(const RunResult& r, const std::string& outDir) {
  const plan::SolveReport& s = r.solve;
  json j = {{"problem", r.problem},
            {"problem_name", r.problemName},
            {"family", r.family},
            {"builtin", r.builtin},
            {"strategy", r.strategy},
            {"seed", r.seed},
            {"scenario", r.scenario},
            {"scenario_time_limit", r.scenarioTimeLimit},
            {"run_dir", fs::relative(r.dir, outDir).string()},
            {"success", r.success},
            {"failure", r.failure},
            {"failed_phase", r.failedPhase},
            {"report_found", r.report},
            {"exit_code", r.exitCode},
            {"time", plan::timesToJson(s.time)},
            {"wall_time", r.wall},
            {"cpu_time", r.cpu},
            {"host", r.host},
            {"cpu_model", r.cpuModel},
            {"commit", r.commit},
            {"physics", nullptr}};
  plan::addCounts(j, s);
  if (r.signal) j["signal"] = r.signal;
  if (r.executed)
    j["physics"] = {{"passed", r.physicsPassed}, {"exit_code", r.execExitCode}, {"wall_time", r.execWall},
                    {"reasons", r.physicsReasons}};
  if (!r.modes.empty()) {
    json modes = json::array();
    for (const auto& m : r.modes)
      modes.push_back({{"grasp", m.mode}, {"passed", m.passed}, {"exit_code", m.exitCode}, {"wall_time", m.wall},
                       {"reasons", m.reasons}});
    j["physics_by_grasp"] = modes;
  }
  return j;
}

RunResult runFromJson(const json& j, const std::string& outDir, const std::string& where, const std::string& at) {
  if (!j.is_object()) throw InputError(where, at, "expected an object");
  const auto get = [&](const json& obj, const std::string& key, const std::string& path) -> const json& {
    return jio::member(obj, key, where, path);
  };
  const auto str = [&](const std::string& key) { return jio::string(get(j, key, at + "." + key), where, at + "." + key); };
  const auto num = [&](const std::string& key) { return jio::number(get(j, key, at + "." + key), where, at + "." + key); };
  const auto count = [&](const std::string& key) {
    return static_cast<int>(jio::integer(get(j, key, at + "." + key), where, at + "." + key));
  };
  const auto flag = [&](const std::string& key) { return jio::boolean(get(j, key, at + "." + key), where, at + "." + key); };
  RunResult r;
  r.problem = str("problem");
  r.problemName = str("problem_name");
  // Written since scenario files became inputs; older results hold built-ins only.
  r.family = j.contains("family") ? str("family") : r.problemName;
  r.builtin = j.contains("builtin") ? flag("builtin") : true;
  r.host = j.contains("host") ? str("host") : "";
  r.cpuModel = j.contains("cpu_model") ? str("cpu_model") : "";
  r.commit = j.contains("commit") ? str("commit") : "";
  r.strategy = str("strategy");
  r.seed = static_cast<std::uint64_t>(jio::integer(get(j, "seed", at + ".seed"), where, at + ".seed"));
  r.scenario = str("scenario");
  r.scenarioTimeLimit = num("scenario_time_limit");
  r.dir = (fs::path(outDir) / str("run_dir")).string();
  r.name = fs::path(r.dir).filename().string();
  r.success = flag("success");
  r.failure = str("failure");
  r.failedPhase = str("failed_phase");
  r.report = flag("report_found");
  r.exitCode = count("exit_code");
  r.signal = j.contains("signal") ? count("signal") : 0;
  r.solve.time = plan::parseTimes(get(j, "time", at + ".time"), where, at + ".time");
  r.wall = num("wall_time");
  r.cpu = num("cpu_time");
  plan::parseCounts(j, r.solve, where, at + ".");
  const json& ph = get(j, "physics", at + ".physics");
  if (!ph.is_null()) {
    const std::string p = at + ".physics";
    r.executed = true;
    r.physicsPassed = jio::boolean(get(ph, "passed", p + ".passed"), where, p + ".passed");
    r.execExitCode = static_cast<int>(jio::integer(get(ph, "exit_code", p + ".exit_code"), where, p + ".exit_code"));
    r.execWall = jio::number(get(ph, "wall_time", p + ".wall_time"), where, p + ".wall_time");
    const json& reasons = get(ph, "reasons", p + ".reasons");
    if (!reasons.is_array()) throw InputError(where, p + ".reasons", "expected an array");
    for (size_t i = 0; i < reasons.size(); ++i)
      r.physicsReasons.push_back(jio::string(reasons[i], where, jio::indexed(p + ".reasons", i)));
  }
  if (j.contains("physics_by_grasp")) {  // written since --grasp took several modes
    const std::string p = at + ".physics_by_grasp";
    const json& modes = j["physics_by_grasp"];
    if (!modes.is_array()) throw InputError(where, p, "expected an array");
    for (size_t i = 0; i < modes.size(); ++i) {
      const std::string q = jio::indexed(p, i);
      RunResult::ModePhysics m;
      m.mode = jio::string(get(modes[i], "grasp", q + ".grasp"), where, q + ".grasp");
      m.passed = jio::boolean(get(modes[i], "passed", q + ".passed"), where, q + ".passed");
      m.exitCode = static_cast<int>(jio::integer(get(modes[i], "exit_code", q + ".exit_code"), where, q + ".exit_code"));
      m.wall = jio::number(get(modes[i], "wall_time", q + ".wall_time"), where, q + ".wall_time");
      const json& reasons = get(modes[i], "reasons", q + ".reasons");
      if (!reasons.is_array()) throw InputError(where, q + ".reasons", "expected an array");
      for (size_t k = 0; k < reasons.size(); ++k)
        m.reasons.push_back(jio::string(reasons[k], where, jio::indexed(q + ".reasons", k)));
      r.modes.push_back(std::move(m));
    }
  }
  return r;
}

BenchResults readResults(const std::string& path) {
  const json j = jio::readFile(path, "the benchmark results");
  const std::string format = j.is_object() ? j.value("format", std::string()) : "";
  if (format != "tangle-bench" && format != "tangle-bench-shard")
    throw InputError(path, "format", "not a tangle-bench results.json or shard.json");
  BenchResults b;
  b.outDir = fs::absolute(fs::path(path)).parent_path().lexically_normal().string();
  const auto get = [&](const json& obj, const std::string& key, const std::string& at) -> const json& {
    return jio::member(obj, key, path, at);
  };
  const auto strings = [&](const json& a, const std::string& at) {
    if (!a.is_array()) throw InputError(path, at, "expected an array of strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < a.size(); ++i) out.push_back(jio::string(a[i], path, jio::indexed(at, i)));
    return out;
  };
  b.command = strings(get(j, "command", "command"), "command");
  b.commandLine = jio::string(get(j, "command_line", "command_line"), path, "command_line");
  b.machine = Machine::fromJson(get(j, "machine", "machine"));
  const json& o = get(j, "options", "options");
  b.options.problems = strings(get(o, "problems", "options.problems"), "options.problems");
  b.options.inputs = o.contains("inputs") ? strings(o["inputs"], "options.inputs") : b.options.problems;
  b.options.runs = static_cast<int>(jio::integer(get(o, "runs", "options.runs"), path, "options.runs"));
  b.options.seed = static_cast<std::uint64_t>(jio::integer(get(o, "seed", "options.seed"), path, "options.seed"));
  b.options.strategy = jio::string(get(o, "strategy", "options.strategy"), path, "options.strategy");
  const json& limit = get(o, "time_limit", "options.time_limit");
  b.options.timeLimit = limit.is_null() ? -1 : jio::number(limit, path, "options.time_limit");
  b.options.jobs = static_cast<int>(jio::integer(get(o, "jobs", "options.jobs"), path, "options.jobs"));
  b.options.execute = jio::boolean(get(o, "execute", "options.execute"), path, "options.execute");
  if (o.contains("grasp")) b.options.grasp = jio::string(o["grasp"], path, "options.grasp");
  if (o.contains("support") && !o["support"].is_null()) b.options.support = jio::string(o["support"], path, "options.support");
  b.options.baselines = jio::boolean(get(o, "baselines", "options.baselines"), path, "options.baselines");
  b.options.out = b.outDir;
  b.executeAvailable = jio::boolean(get(o, "execute_available", "options.execute_available"), path,
                                    "options.execute_available");
  b.benchSeconds = jio::number(get(j, "bench_seconds", "bench_seconds"), path, "bench_seconds");
  const json& runs = get(j, "runs", "runs");
  if (!runs.is_array()) throw InputError(path, "runs", "expected an array");
  for (size_t i = 0; i < runs.size(); ++i) b.runs.push_back(runFromJson(runs[i], b.outDir, path, jio::indexed("runs", i)));
  if (j.contains("scenarios")) {
    const json& sc = j["scenarios"];
    if (!sc.is_array()) throw InputError(path, "scenarios", "expected an array");
    for (size_t i = 0; i < sc.size(); ++i) {
      const std::string at = jio::indexed("scenarios", i);
      const json& e = sc[i];
      if (!e.is_object()) throw InputError(path, at, "expected an object");
      const auto str = [&](const std::string& k) { return jio::string(get(e, k, at + "." + k), path, at + "." + k); };
      ScenarioEntry s;
      s.key = str("key");
      s.name = str("name");
      s.family = str("family");
      s.path = str("file");
      s.sha256 = str("sha256");
      s.builtin = jio::boolean(get(e, "builtin", at + ".builtin"), path, at + ".builtin");
      s.timeLimit = jio::number(get(e, "time_limit", at + ".time_limit"), path, at + ".time_limit");
      b.scenarios.push_back(std::move(s));
    }
  }
  if (format == "tangle-bench-shard") {
    b.shard = get(j, "shard", "shard");
    for (const char* k : {"index", "count", "runs_total"})
      if (!b.shard.is_object() || !b.shard.contains(k) || !b.shard[k].is_number_integer() || b.shard[k].get<long>() < 1)
        throw InputError(path, std::string("shard.") + k, "expected a positive integer");
  }
  b.merged = j.value("merged", json());
  b.slurm = j.value("slurm", json());
  b.baselines = j.value("baselines", json());
  if (b.baselines.is_object()) b.baselineTable = b.baselines.value("table", std::string());
  return b;
}

}  // namespace tangle::bench
