#include "bench/writers.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench/runner.hpp"
#include "bench/stats.hpp"
#include "bench/text.hpp"
#include "plan/vocabulary.hpp"
#include "sim/world.hpp"

namespace tangle::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Table I of the paper (five runs each, their hardware, MoveIt!; completion rate 100 %).
struct PaperRow {
  const char* key;
  double mean, stddev;
  int graspSwitches;
};
constexpr PaperRow kPaper[] = {{"takeout", 85.6, 16.2, 4},
                               {"flipreinsert", 91.2, 26.9, 7},
                               {"changehole", 65.8, 29.2, 3},
                               {"centerhook", 182, 275, 19}};
constexpr int kPaperRuns = 5;

// The OMPL log's enum of failed phases: none, every phase a `tangle solve` reports, crashed
// (no report). (resume happens only in replans.)
std::vector<std::string> logPhases() {
  std::vector<std::string> p{"none"};
  for (plan::FailedPhase f : {plan::FailedPhase::Input, plan::FailedPhase::RingPlanning, plan::FailedPhase::FirstGrasp,
                              plan::FailedPhase::GraspSearch, plan::FailedPhase::Handoff, plan::FailedPhase::Retreat,
                              plan::FailedPhase::FinalRelease, plan::FailedPhase::TimeLimit})
    p.push_back(plan::nameString(f));
  p.push_back("crashed");
  return p;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' || c == '\r' ? ' ' : c);
  return q + "\"";
}

std::string runsTable(const BenchResults& b) {
  const std::vector<RunResult>& runs = b.runs;
  const Options& o = b.options;
  const bool executed = b.executed();
  std::ostringstream t;
  t << "| problem | strategy | runs | solved | mean (s) | std (s) | median (s) | p95 (s) | set-up (s) | ring (s) | grasp search (s) "
       "| arm planning (s) | simplification (s) | grasp switches | arm-planning calls | (total - set-up) / recheck |";
  // One physics column per grasp mode (--grasp friction,weld), named by the mode when several.
  const std::vector<std::string> modes = graspModesOf(o);
  const int modeColumns = executed ? static_cast<int>(std::max<std::size_t>(1, modes.size())) : 0;
  if (executed) {
    if (modes.size() > 1)
      for (const std::string& m : modes) t << " physics passed (" << m << ") |";
    else
      t << " physics passed |";
  }
  t << " paper (their hardware, MoveIt!): solved | paper (their hardware, MoveIt!): mean (s) "
       "| paper (their hardware, MoveIt!): std (s) | paper (their hardware, MoveIt!): grasp switches |\n|";
  const int cols = 16 + modeColumns + 4;
  for (int i = 0; i < cols; ++i) t << (i < 2 ? "---|" : "--:|");
  t << "\n";
  std::string lastProblem;
  for (const Group& g : groups(runs, o)) {
    const Stats s = solveTimes(g);
    const double checkRatio = planningOverRecheck(g);
    const bool first = g.problem != lastProblem;
    lastProblem = g.problem;
    char solved[64];
    std::snprintf(solved, sizeof solved, "%zu/%zu (%.0f %%)", g.ok.size(), g.all.size(),
                  g.all.empty() ? 0.0 : 100.0 * static_cast<double>(g.ok.size()) / static_cast<double>(g.all.size()));
    const std::string label =
        g.builtin ? g.problemName : g.problemName + " (" + std::to_string(g.scenarios) + " scenario file" + (g.scenarios == 1 ? ")" : "s)");
    t << "| " << (first ? label : "") << " | " << g.strategy << " | " << g.all.size() << " | " << solved
      << " | " << secs(s.mean) << " | " << secs(s.stddev) << " | " << secs(s.median) << " | " << secs(s.p95) << " | "
      << secs(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.setup; })) << " | "
      << secs(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.ringPlanning; })) << " | "
      << secs(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.graspSearch; })) << " | "
      << secs(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.armPlanning; })) << " | "
      << secs(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.simplification; })) << " | "
      << (g.ok.empty() ? "-" : fmt("%.1f", meanOf(g.ok, [](const RunResult& r) { return r.solve.graspSwitches; }))) << " | "
      << (g.ok.empty() ? "-" : fmt("%.1f", meanOf(g.ok, [](const RunResult& r) { return r.solve.armPlanningCalls; }))) << " | "
      << (std::isfinite(checkRatio) ? fmt("%.0f", checkRatio) + "x" : "-") << " |";
    for (int k = 0; k < modeColumns; ++k) {
      int passed = 0, tried = 0;
      for (const RunResult* r : g.all) {
        if (modes.size() <= 1) {
          tried += r->executed;
          passed += r->executed && r->physicsPassed;
          continue;
        }
        for (const auto& m : r->modes)
          if (m.mode == modes[static_cast<std::size_t>(k)]) {
            ++tried;
            passed += m.passed;
          }
      }
      t << " " << passed << "/" << g.all.size() << (tried < static_cast<int>(g.all.size()) ? " (" + std::to_string(tried) + " executed)" : "")
        << " |";
    }
    const PaperRow* p = nullptr;
    for (const auto& row : kPaper)
      if (g.builtin && g.problem == row.key) p = &row;
    if (first && p)
      t << " " << kPaperRuns << "/" << kPaperRuns << " (100 %) | " << secs(p->mean) << " | " << secs(p->stddev) << " | "
        << p->graspSwitches << " |\n";
    else
      t << "  |  |  |  |\n";
  }
  t << "\nTimes are `tangle solve`'s own total plan time (report.json `time.total`) over the solved runs, phases are "
       "means over the solved runs; seeds "
    << o.seed << ".." << o.seed + static_cast<std::uint64_t>(o.runs) - 1 << ", " << o.jobs
    << " run(s) at a time. Set-up (loading and compiling the models and the roadmap) is part of the total. "
       "(total - set-up) / recheck is the median over the solved runs of the planning time over the time one more "
       "collision check of the run's own plan's samples takes (report.json `time.recheck`): the planning's cost in "
       "units of its plan's check cost, which does not depend on the machine's speed. The paper's numbers are its Table I (five runs each on its own hardware, with MoveIt!).\n";
  if (!o.support.empty())
    t << "\nSupports: `--support " << o.support
      << "` for every solve instead of the scenarios' own (a resting end is settled by physics first, docs/physics.md).\n";
  std::vector<const RunResult*> failed;
  for (const RunResult& r : runs)
    if (!r.success) failed.push_back(&r);
  if (!failed.empty()) {
    t << "\nFailed runs:\n";
    for (const RunResult* r : failed)
      t << "- " << r->problemName << " " << r->strategy << " seed " << r->seed << ": " << r->failedPhase << ": "
        << oneLine(r->failure) << " (" << secs(r->solve.time.total) << " s)\n";
  }
  // Is the time limit honoured? The slowest run of all against its limit (report.json time).
  const RunResult* slowest = nullptr;
  double worst = -1;
  for (const RunResult& r : runs) {
    const double limit = o.timeLimit > 0 ? o.timeLimit : r.scenarioTimeLimit;
    if (r.report && r.solve.time.total / limit > worst) {
      worst = r.solve.time.total / limit;
      slowest = &r;
    }
  }
  if (slowest)
    t << "\nTime limit: the slowest run (" << slowest->problemName << " " << slowest->strategy << " seed "
      << slowest->seed << ", " << (slowest->success ? "solved" : "failed") << ") returned after "
      << secs(slowest->solve.time.total) << " s, " << fmt("%.1f", 100.0 * worst) << " % of its limit of "
      << secs(o.timeLimit > 0 ? o.timeLimit : slowest->scenarioTimeLimit) << " s.\n";
  if (executed) {
    bool any = false;
    for (const RunResult& r : runs) {
      const auto failed = [&](const std::string& mode, const std::vector<std::string>& reasons) {
        if (!any) t << "\nPhysics failures (`tangle execute`):\n";
        any = true;
        t << "- " << r.problemName << " " << r.strategy << " seed " << r.seed << (mode.empty() ? "" : " (" + mode + ")")
          << ": " << (reasons.empty() ? std::string("failed") : oneLine(reasons.front())) << "\n";
      };
      if (modes.size() > 1) {
        for (const auto& m : r.modes)
          if (!m.passed) failed(m.mode, m.reasons);
      } else if (r.executed && !r.physicsPassed) {
        failed("", r.physicsReasons);
      }
    }
  }
  t << "\n" << b.machine.line() << "\n";
  return t.str();
}

}  // namespace

std::string markdownTable(const BenchResults& b) {
  std::string table = runsTable(b);
  if (!b.baselineTable.empty())
    table += "\nLevel 1 alone (`bench_ring`): the shipped roadmap against OMPL planners from scratch\n\n" + b.baselineTable;
  return table;
}

std::string csv(const BenchResults& b) {
  const bool execute = b.executed();
  std::ostringstream c;
  c << "problem,strategy,seed,success,failed_phase,failure,exit_code,time_total,time_ring_planning,time_grasp_search,"
       "time_arm_planning,time_simplification,time_setup,time_recheck,wall_time,cpu_time,grasp_switches,arm_planning_calls,grasps_evaluated,"
       "backtracks,samples,motion_seconds,physics_passed,run_dir,group\n";
  for (const RunResult& r : b.runs) {
    c << r.problem << "," << r.strategy << "," << r.seed << "," << (r.success ? 1 : 0) << "," << r.failedPhase << ","
      << csvField(oneLine(r.failure)) << "," << (r.signal ? -r.signal : r.exitCode) << "," << fmt("%.9g", r.solve.time.total)
      << "," << fmt("%.9g", r.solve.time.ringPlanning) << "," << fmt("%.9g", r.solve.time.graspSearch) << "," << fmt("%.9g", r.solve.time.armPlanning) << ","
      << fmt("%.9g", r.solve.time.simplification) << "," << fmt("%.9g", r.solve.time.setup) << ","
      << fmt("%.9g", r.solve.time.recheck) << "," << fmt("%.6f", r.wall) << "," << fmt("%.6f", r.cpu) << "," << r.solve.graspSwitches
      << "," << r.solve.armPlanningCalls << "," << r.solve.graspsEvaluated << "," << r.solve.backtracks << "," << r.solve.samples << ","
      << fmt("%.9g", r.solve.motionSeconds) << "," << (execute && r.executed ? (r.physicsPassed ? "1" : "0") : "") << ","
      << csvField(r.dir) << "," << csvField(r.builtin ? r.problem : r.family) << "\n";
  }
  return c.str();
}

json resultsJson(const BenchResults& b) {
  const Options& o = b.options;
  json results = {{"format", b.shard.is_null() ? "tangle-bench" : "tangle-bench-shard"},
                  {"version", 1},
                  {"command", b.command},
                  {"command_line", b.commandLine},
                  {"machine", b.machine.toJson()},
                  {"options",
                   {{"inputs", o.inputs},
                    {"problems", o.problems},
                    {"runs", o.runs},
                    {"seed", o.seed},
                    {"strategy", o.strategy},
                    {"time_limit", o.timeLimit > 0 ? json(o.timeLimit) : json(nullptr)},
                    {"jobs", o.jobs},
                    {"execute", o.execute},
                    {"grasp", o.grasp},
                    {"support", o.support.empty() ? json(nullptr) : json(o.support)},
                    {"execute_available", b.executeAvailable},
                    {"baselines", o.baselines}}},
                  {"bench_seconds", b.benchSeconds}};
  json scenarios = json::array();
  for (const ScenarioEntry& e : b.scenarios) scenarios.push_back(scenarioToJson(e));
  results["scenarios"] = scenarios;
  if (!b.shard.is_null()) results["shard"] = b.shard;
  if (!b.merged.is_null()) results["merged"] = b.merged;
  if (!b.slurm.is_null()) results["slurm"] = b.slurm;
  json summary = json::array();
  for (const Group& g : groups(b.runs, o)) summary.push_back(groupSummary(g, b.executed()));
  results["summary"] = summary;
  json paper = json::array();
  for (const auto& p : kPaper)
    paper.push_back({{"problem", p.key}, {"runs", kPaperRuns}, {"success_rate", 1.0}, {"time_mean", p.mean},
                     {"time_std", p.stddev}, {"grasp_switches_mean", p.graspSwitches}});
  results["paper"] = {{"source", "Table I, their hardware, MoveIt!"}, {"rows", paper}};
  json jr = json::array();
  for (const RunResult& r : b.runs) jr.push_back(runToJson(r, b.outDir));
  results["runs"] = jr;
  results["baselines"] = b.baselines;
  return results;
}

// One OMPL benchmark log per problem (the format holds one experiment per file), planners
// tangle-lazy / tangle-eager; ompl_benchmark_statistics turns it into an SQLite database.
std::string omplLog(const BenchResults& b, const std::string& problem) {
  const Options& o = b.options;
  const Machine& m = b.machine;
  const bool execute = b.executed();
  std::vector<const RunResult*> mine;
  for (const RunResult& r : b.runs)
    if (r.problem == problem) mine.push_back(&r);
  if (mine.empty()) return "";
  const RunResult& any = *mine.front();
  std::ostringstream l;
  l << "OMPL version " << m.ompl << "\n";
  l << "Experiment " << any.problemName << "\n";
  std::string sha;
  for (const ScenarioEntry& e : b.scenarios)
    if (e.key == problem) sha = e.sha256;
  l << "6 experiment properties\n";
  l << "scenario TEXT = " << any.scenario << "\n";
  l << "scenario_sha256 TEXT = " << sha << "\n";
  l << "family TEXT = " << any.family << "\n";
  l << "tangle_commit TEXT = " << m.commit << (m.dirty ? "+dirty" : "") << "\n";
  l << "mujoco_version TEXT = " << m.mujoco << "\n";
  l << "jobs INTEGER = " << o.jobs << "\n";
  l << "Running on " << m.hostname << "\n";
  l << "Starting at " << m.date << "\n";
  l << "<<<|\n" << b.commandLine << "\n|>>>\n";
  l << "<<<|\n" << m.cpu << " (" << m.cores << " logical cores)\n|>>>\n";
  l << o.seed << " is the random seed\n";
  l << fmt("%.17g", o.timeLimit > 0 ? o.timeLimit : any.scenarioTimeLimit) << " seconds per run\n";
  l << "0 MB per run\n";
  l << o.runs << " runs per planner\n";
  l << fmt("%.6f", b.benchSeconds) << " seconds spent to collect the data\n";
  l << "1 enum types\nfailed_phase";
  const std::vector<std::string> phases = logPhases();
  for (const auto& p : phases) l << "|" << p;
  l << "\n";
  const auto strategies = strategiesOf(o);
  l << strategies.size() << " planners\n";
  for (const auto& s : strategies) {
    l << "tangle-" << s << "\n";
    l << "1 common properties\nstrategy = " << s << "\n";
    std::vector<std::pair<std::string, std::string>> props{
        {"time", "REAL"},           {"solved", "BOOLEAN"},           {"failed_phase", "ENUM"},
        {"seed", "INTEGER"},        {"wall_time", "REAL"},           {"cpu_time", "REAL"},
        {"ring_planning_time", "REAL"}, {"grasp_search_time", "REAL"}, {"arm_planning_time", "REAL"},
        // not "simplification_time": the script would add it to "time" (ours already includes it)
        {"simplify_time", "REAL"},  {"grasp_switches", "INTEGER"},   {"arm_planning_calls", "INTEGER"},
        {"grasps_evaluated", "INTEGER"}, {"backtracks", "INTEGER"},  {"samples", "INTEGER"},
        {"motion_seconds", "REAL"}};
    if (execute) props.push_back({"physics_passed", "BOOLEAN"});
    l << props.size() << " properties for each run\n";
    for (const auto& [name, type] : props) l << name << " " << type << "\n";
    std::vector<const RunResult*> rs;
    for (const RunResult* r : mine)
      if (r->strategy == s) rs.push_back(r);
    l << rs.size() << " runs\n";
    for (const RunResult* r : rs) {
      const auto phase = std::find(phases.begin(), phases.end(), r->success ? "none" : r->failedPhase);
      const long phaseIndex = phase == phases.end() ? static_cast<long>(phases.size()) - 1 : phase - phases.begin();
      const bool have = r->report;  // counts are unknown when the child left no report
      l << fmt("%.9g", r->solve.time.total) << "; " << (r->success ? 1 : 0) << "; " << phaseIndex << "; " << r->seed << "; "
        << fmt("%.6f", r->wall) << "; " << fmt("%.6f", r->cpu) << "; " << (have ? fmt("%.9g", r->solve.time.ringPlanning) : "") << "; "
        << (have ? fmt("%.9g", r->solve.time.graspSearch) : "") << "; " << (have ? fmt("%.9g", r->solve.time.armPlanning) : "") << "; "
        << (have ? fmt("%.9g", r->solve.time.simplification) : "") << "; " << (have ? std::to_string(r->solve.graspSwitches) : "") << "; "
        << (have ? std::to_string(r->solve.armPlanningCalls) : "") << "; " << (have ? std::to_string(r->solve.graspsEvaluated) : "")
        << "; " << (have ? std::to_string(r->solve.backtracks) : "") << "; " << (have ? std::to_string(r->solve.samples) : "")
        << "; " << (have ? fmt("%.9g", r->solve.motionSeconds) : "") << "; ";
      if (execute) l << (r->executed ? (r->physicsPassed ? "1" : "0") : "") << "; ";
      l << "\n";
    }
    l << ".\n";
  }
  return l.str();
}

bool plotTimes(const std::string& dir) {
  const std::string script = sim::sourcePath("bench/plot_times.py");
  // Debian's interpreter first: python3-matplotlib is installed for it, not for a python3 that
  // may come earlier on PATH (pyenv, venv).
  const std::vector<std::string> python = ::access("/usr/bin/python3", X_OK) == 0
                                              ? std::vector<std::string>{"/usr/bin/python3"}
                                              : std::vector<std::string>{"/usr/bin/env", "python3"};
  std::vector<std::string> plot = python;
  plot.insert(plot.end(), {script, dir + "/results.csv", dir + "/times"});
  // Not DIR/plot.log: DIR/*.log are the OMPL logs, for `ompl_benchmark_statistics DIR/*.log`.
  fs::create_directories(fs::path(dir) / "logs");
  const std::string log = dir + "/logs/plot.log";
  const Exit e = runToEnd(plot, log);
  if (e.code != 0)
    std::fprintf(stderr, "tangle-bench: no plots (%s exited %d): %s\n", script.c_str(), e.code,
                 oneLine(readText(log)).substr(0, 300).c_str());
  return e.code == 0;
}

std::string writeOutputs(const BenchResults& b, const std::string& dir) {
  const std::string table = markdownTable(b);
  writeFile(fs::path(dir) / "results.json", resultsJson(b).dump(1) + "\n");
  writeFile(fs::path(dir) / "results.csv", csv(b));
  writeFile(fs::path(dir) / "table.md", table);
  for (const auto& p : b.options.problems) writeFile(fs::path(dir) / (p + ".log"), omplLog(b, p));
  plotTimes(dir);
  return table;
}

}  // namespace tangle::bench
