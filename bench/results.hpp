#pragma once
// tangle-bench's data: what was asked (Options), on what machine, the run list (RunSpec) and what
// each run gave (RunResult). results.json holds all of it, so the writers (bench/writers.hpp)
// work the same on results just measured and on results read back from disk.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "plan/report.hpp"

namespace tangle::bench {

struct Options {
  // --problems as given (built-in names, "all", scenario files, folders; paths made absolute)
  // and the scenario keys they expand to (bench/campaign.hpp), in order.
  std::vector<std::string> inputs{"all"};
  std::vector<std::string> problems;
  int runs = 5;
  std::uint64_t seed = 1;
  std::string strategy = "lazy";  // lazy, eager or both
  double timeLimit = -1;          // <= 0: each scenario's
  int jobs = 1;
  bool execute = false, baselines = false;
  std::string grasp = "friction";  // with execute: `tangle execute --grasp` per mode, comma-separated
                                   // ("friction", "weld", "friction,weld": a column per mode)
  std::string support;             // "": each scenario's supports; else `tangle solve --support` (WORD or START,GOAL)
  std::string out;
};
std::vector<std::string> strategiesOf(const Options& o);  // "both": lazy, eager
std::vector<std::string> graspModesOf(const Options& o);  // "friction,weld": friction, weld

struct Machine {
  std::string cpu = "unknown", hostname = "unknown", mujoco, ompl, commit = "unknown", date;
  std::string loadStart, loadEnd;  // /proc/loadavg: other work on the machine skews every time
  unsigned cores = 0;
  bool dirty = false;

  nlohmann::json toJson() const;
  static Machine fromJson(const nlohmann::json& j);
  std::string line() const;  // "Machine: ..." under the table
};

// One scenario of a campaign. Built-in: key "takeout", name and family "TakeOut". A file
// DIR/changehole/changehole-3.yaml: key and name "changehole-3", family "changehole" (the table
// has one row per family and strategy; the OMPL logs one experiment per key).
struct ScenarioEntry {
  std::string key, name, family, path, sha256;  // path absolute; sha256 of the file's bytes
  bool builtin = false;
  double timeLimit = 30;  // the scenario's own (planning.time_limit)
  bool operator==(const ScenarioEntry&) const = default;
};

// One `tangle solve` (and `tangle execute`) child.
struct RunSpec {
  std::string problem, problemName, family, strategy, scenario, dir, name;  // problem: the scenario key
  bool builtin = false;
  std::uint64_t seed = 1;
  double scenarioTimeLimit = 30;
};

struct RunResult : RunSpec {
  // tangle solve: its report.json (report: whether there was one), exit and times. `success`
  // also needs exit 0 and a plan.json; failedPhase adds "crashed" (no report, or no reason given).
  bool report = false, success = false;
  std::string failure, failedPhase;
  int exitCode = -1, signal = 0;
  double wall = 0, cpu = 0;
  plan::SolveReport solve;
  // where it ran (results.json; a merge of shards from several nodes keeps each run's own)
  std::string host, cpuModel, commit;
  // tangle execute, the first grasp mode's (graspModesOf)
  bool executed = false, physicsPassed = false;
  int execExitCode = -1;
  double execWall = 0;
  std::vector<std::string> physicsReasons;
  // every grasp mode's, in graspModesOf order (the first is the fields above)
  struct ModePhysics {
    std::string mode;
    bool passed = false;
    int exitCode = -1;
    double wall = 0;
    std::vector<std::string> reasons;
  };
  std::vector<ModePhysics> modes;
};

struct BenchResults {
  std::vector<std::string> command;
  std::string commandLine, outDir;  // outDir: absolute; run folders are below it
  Machine machine;
  Options options;
  bool executeAvailable = false;
  double benchSeconds = 0;
  std::vector<ScenarioEntry> scenarios;
  std::vector<RunResult> runs;
  nlohmann::json shard;   // a shard folder's shard.json: {"index", "count", "runs_total"}; else null
  nlohmann::json merged;  // a merge's shards: [{dir, index, command_line, host, bench_seconds}]; else null
  nlohmann::json slurm;   // the --slurm job: ids, tasks, cap, submit -> merged seconds; else null
  nlohmann::json baselines;  // bench_ring's command, exit, time and table; null without --baselines
  std::string baselineTable;

  bool executed() const { return options.execute && executeAvailable; }
};

// One run in results.json (its folder relative to outDir), and back.
nlohmann::json runToJson(const RunResult& r, const std::string& outDir);
RunResult runFromJson(const nlohmann::json& j, const std::string& outDir, const std::string& where,
                      const std::string& field);
// results.json or a shard's shard.json (bench/writers.hpp writes both) read back; its folder
// becomes outDir. Throws InputError naming the file and the field.
BenchResults readResults(const std::string& path);

nlohmann::json scenarioToJson(const ScenarioEntry& s);

}  // namespace tangle::bench
