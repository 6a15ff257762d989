// tangle-bench: the paper's Table I, measured. Every run is one child process
//   tangle solve SCENARIO.yaml --seed S+i --strategy X [--time-limit T] --out DIR/runs/KEY-X-SEED
// (OMPL seeds its RNG once per process, so a run's plan depends only on its own arguments and
// --jobs changes nothing but the timing). Its report.json gives the numbers; we add its wall and
// CPU time and, with --execute, the physics verdict of `tangle execute`.
//   tangle-bench [--problems NAME|all|FILE.yaml|FOLDER ...] [--runs N] [--seed S]
//                [--strategy lazy|eager|both] [--time-limit S] [--support W|START,GOAL] [--jobs J]
//                [--execute [--grasp friction|weld|friction,weld]] [--baselines]
//                [--shard K/N | --slurm [--partition P] [--tasks N] [--max-running M] [--time T]
//                 [--cpus-per-task C] [--mem M] [--no-wait]] --out DIR
//   tangle-bench merge SHARD_DIR... --out DIR
//   tangle-bench resubmit DIR [--no-wait]
// Writes DIR/results.json, DIR/results.csv, DIR/table.md, DIR/<scenario>.log (OMPL benchmark log
// format, one experiment per file: `ompl_benchmark_statistics DIR/*.log` parses them; other logs
// go to DIR/logs/), DIR/times.png and DIR/times.svg (bench/plot_times.py). Prints the table on
// stdout; progress on stderr. With --shard K/N: only shard K's runs, DIR/shard.json and
// DIR/runs/ (merge makes the outputs). With --slurm: the campaign as a job array
// (bench/slurm_campaign.hpp, docs/cluster.md), merged into DIR.
// Exit codes: 0 the benchmark ran (failed runs are results, shown in the table), 2 bad input,
// 3 internal error (e.g. the tangle binary is missing), 4 Slurm tasks failed or are missing
// (`tangle-bench resubmit DIR` reruns only them).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench/campaign.hpp"
#include "bench/machine.hpp"
#include "bench/merge.hpp"
#include "bench/results.hpp"
#include "bench/runner.hpp"
#include "bench/slurm.hpp"
#include "bench/slurm_campaign.hpp"
#include "bench/text.hpp"
#include "bench/writers.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tangle::bench;

[[noreturn]] void badInput(const std::string& msg) { throw tangle::InputError("command line", "", msg); }

struct Invocation {
  Options options;
  std::optional<tangle::slurm::Shard> shard;
  bool slurm = false;
  SlurmOptions slurmOptions;
};

[[noreturn]] void help(const CLI::App& app) {
  std::fputs(app.help().c_str(), stdout);
  std::fputs("\nAlso:\n  tangle-bench merge SHARD_DIR... --out DIR   the outputs of one run from its shards\n"
             "  tangle-bench resubmit DIR [--no-wait]        rerun a --slurm campaign's failed or missing shards, merge\n",
             stdout);
  std::exit(0);
}

Invocation parse(int argc, char** argv) {
  Invocation inv;
  Options& o = inv.options;
  std::string shard;
  SlurmOptions& so = inv.slurmOptions;
  CLI::App app{"tangle-bench: the paper's Table I, measured (one `tangle solve` process per run)"};
  app.add_option("--problems", o.inputs,
                 "built-in problems (takeout,flipreinsert,changehole,centerhook or all), scenario .yaml files, "
                 "folders of them (every *.yaml below, sorted); comma-separated or several values")
      ->delimiter(',');
  app.add_option("--runs", o.runs, "runs (seeds) per scenario and strategy");
  app.add_option("--seed", o.seed, "first seed (runs use seed, seed+1, ...)");
  app.add_option("--strategy", o.strategy, "lazy, eager or both");
  app.add_option("--time-limit", o.timeLimit, "seconds per solve (default: each scenario's)");
  app.add_option("--jobs", o.jobs, "solves run at a time (changes only the timing)");
  app.add_flag("--execute", o.execute, "also run `tangle execute` on every plan (physics verdict)");
  app.add_option("--grasp", o.grasp,
                 "with --execute: friction, weld or friction,weld (a physics column per mode; docs/physics.md)");
  app.add_option("--support", o.support,
                 "real, resting, fixture or START,GOAL: every solve's ring supports instead of the scenario's "
                 "(`tangle solve --support`; docs/physics.md)");
  app.add_flag("--baselines", o.baselines, "also run bench_ring (level 1 against OMPL planners from scratch)");
  app.add_option("--shard", shard, "K/N: run only shard K of N of the runs, write a shard folder (see merge)");
  app.add_flag("--slurm", inv.slurm, "run the campaign as a Slurm job array of shards, wait, merge");
  app.add_option("--partition", so.partition, "--slurm: the partition (default: the cluster's)");
  app.add_option("--tasks", so.tasks, "--slurm: array tasks = shards (default: one per " + std::to_string(kRunsPerTask) + " runs)");
  app.add_option("--max-running", so.maxRunning, "--slurm: at most this many tasks at once (%M)");
  app.add_option("--time", so.time, "--slurm: time limit per task, Slurm syntax (default: the partition's)");
  app.add_option("--cpus-per-task", so.cpusPerTask, "--slurm: CPUs per task (a solve runs two threads)");
  app.add_option("--mem", so.memory, "--slurm: memory per task, e.g. 1G (default: the partition's)");
  app.add_flag("--no-wait", so.noWait, "--slurm: submit and return (then: tangle-bench resubmit DIR)");
  app.add_option("--out", o.out, "output folder")->required();
  app.set_help_flag();
  app.add_flag_callback("-h,--help", [&app] { help(app); }, "this help");
  app.parse(argc, argv);
  if (o.runs < 1) badInput("--runs: must be at least 1, not " + std::to_string(o.runs));
  if (o.jobs < 1) badInput("--jobs: must be at least 1, not " + std::to_string(o.jobs));
  if (graspModesOf(o).empty()) badInput("--grasp: give friction, weld or friction,weld");
  for (const std::string& g : graspModesOf(o))
    if (g != "friction" && g != "weld") badInput("--grasp: unknown grasp mode '" + g + "' (friction, weld)");
  if (app.count("--support")) tangle::planner::parseSupportPair(o.support, "command line", "--support");
  if (o.seed < 1 || o.seed > (~0ull >> 2)) badInput("--seed: must be a positive integer");
  if (app.count("--time-limit") && !(o.timeLimit > 0 && std::isfinite(o.timeLimit)))
    badInput("--time-limit: must be a positive number of seconds, not " + fmt("%g", o.timeLimit));
  if (o.strategy != "lazy" && o.strategy != "eager" && o.strategy != "both")
    badInput("--strategy: must be lazy, eager or both, not '" + o.strategy + "'");
  if (app.count("--shard")) inv.shard = tangle::slurm::parseShard(shard);
  for (const char* flag : {"--partition", "--tasks", "--max-running", "--time", "--cpus-per-task", "--mem", "--no-wait"})
    if (app.count(flag) && !inv.slurm) badInput(std::string(flag) + ": only with --slurm");
  if (inv.slurm && inv.shard) badInput("--shard and --slurm: --slurm makes the shards itself");
  if (inv.slurm) {
    if (app.count("--tasks") && so.tasks < 1) badInput("--tasks: must be at least 1, not " + std::to_string(so.tasks));
    if (so.maxRunning < 0) badInput("--max-running: must be at least 1, not " + std::to_string(so.maxRunning));
    if (so.cpusPerTask < 1) badInput("--cpus-per-task: must be at least 1, not " + std::to_string(so.cpusPerTask));
    if (!so.time.empty()) tangle::slurm::parseTimeLimit(so.time);
  }
  o.inputs = absoluteInputs(o.inputs);
  return inv;
}

std::string selfPath() { return fs::read_symlink("/proc/self/exe").string(); }

std::vector<std::string> commandOf(int argc, char** argv) { return {argv, argv + argc}; }

int bench(int argc, char** argv) {
  const Invocation inv = parse(argc, argv);
  BenchResults b;
  b.options = inv.options;
  Options& o = b.options;
  // Every scenario file is read and checked before anything runs.
  b.scenarios = resolveScenarios(o.inputs);
  o.problems.clear();
  for (const ScenarioEntry& e : b.scenarios) o.problems.push_back(e.key);
  const fs::path self = selfPath();
  const std::string tangle = (self.parent_path() / "tangle").string();
  if (::access(tangle.c_str(), X_OK) != 0) throw std::runtime_error("no tangle binary next to tangle-bench: " + tangle);
  fs::create_directories(fs::path(o.out) / "runs");
  b.outDir = fs::absolute(o.out).lexically_normal().string();
  b.command = commandOf(argc, argv);
  for (const auto& a : b.command) b.commandLine += (b.commandLine.empty() ? "" : " ") + a;
  b.machine = probeMachine();
  if (inv.slurm) return runOnSlurm(b, inv.slurmOptions, self.string());

  std::vector<RunSpec> specs = runList(o, b.scenarios, b.outDir);
  const std::size_t total = specs.size();
  if (inv.shard) {
    std::vector<RunSpec> mine;
    for (std::size_t i : tangle::slurm::shardPositions(total, *inv.shard)) mine.push_back(specs[i]);
    specs = std::move(mine);
    b.shard = {{"index", inv.shard->index}, {"count", inv.shard->count}, {"runs_total", total}};
  }
  b.executeAvailable = o.execute && executeAvailable(tangle, b.outDir);
  std::fprintf(stderr, "tangle-bench: %zu runs (%zu scenario(s) x %zu strateg%s x %d seeds from %llu)%s, %d at a time -> %s\n",
               specs.size(), b.scenarios.size(), strategiesOf(o).size(), strategiesOf(o).size() == 1 ? "y" : "ies",
               o.runs, static_cast<unsigned long long>(o.seed),
               inv.shard ? (", shard " + tangle::slurm::toString(*inv.shard) + " of " + std::to_string(total)).c_str() : "",
               o.jobs, b.outDir.c_str());
  b.runs = runAll(specs, o, tangle, b.executeAvailable, b.benchSeconds);
  for (RunResult& r : b.runs) {
    r.host = b.machine.hostname;
    r.cpuModel = b.machine.cpu;
    r.commit = b.machine.commit;
  }
  b.machine.loadEnd = loadAverage();
  if (o.baselines && (!inv.shard || inv.shard->index == 1)) {  // a campaign's baselines run once
    b.baselines = runBaselines(o, (self.parent_path() / "bench_ring").string(), b.outDir);
    if (b.baselines.is_object()) b.baselineTable = b.baselines.value("table", std::string());
  }
  if (inv.shard) {
    writeFile(shardFile(b.outDir), resultsJson(b).dump(1) + "\n");
    int solved = 0;
    for (const RunResult& r : b.runs) solved += r.success;
    std::printf("shard %s: %zu of %zu runs, %d solved -> %s\n", tangle::slurm::toString(*inv.shard).c_str(),
                b.runs.size(), total, solved, shardFile(b.outDir).c_str());
    return 0;
  }
  const std::string table = writeOutputs(b, b.outDir);
  std::fputs(table.c_str(), stdout);
  std::fflush(stdout);
  return 0;
}

int merge(int argc, char** argv) {
  std::vector<std::string> shards;
  std::string out;
  CLI::App app{"tangle-bench merge: one run's outputs (table.md, results.json/csv, OMPL logs, plots) from its shards"};
  app.add_option("shards", shards, "shard folders (tangle-bench --shard K/N --out SHARD_DIR)")->required();
  app.add_option("--out", out, "output folder")->required();
  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  }
  const std::string table = mergeAndWrite(shards, out, commandOf(argc, argv));
  std::fputs(table.c_str(), stdout);
  std::fflush(stdout);
  return 0;
}

int resubmit(int argc, char** argv) {
  std::string out;
  bool noWait = false;
  CLI::App app{"tangle-bench resubmit: rerun a --slurm campaign's failed or missing shards, wait, merge"};
  app.add_option("dir", out, "the campaign's --out folder")->required();
  app.add_flag("--no-wait", noWait, "submit and return");
  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  }
  return resubmitCampaign(out, noWait, commandOf(argc, argv));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string sub = argc > 1 ? argv[1] : "";
    if (sub == "merge") return merge(argc, argv);
    if (sub == "resubmit") return resubmit(argc, argv);
    return bench(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tangle-bench: command line: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const tangle::InputError& e) {
    std::fprintf(stderr, "tangle-bench: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const tangle::slurm::Error& e) {
    std::fprintf(stderr, "tangle-bench: Slurm: %s\n", oneLine(e.what()).c_str());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tangle-bench: internal error: %s\n", oneLine(e.what()).c_str());
    return 3;
  }
}
