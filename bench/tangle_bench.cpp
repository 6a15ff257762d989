// tangle-bench: the paper's Table I, measured. Every run is one child process
//   tangle solve scenarios/P.yaml --seed S+i --strategy X [--time-limit T] --out DIR/runs/P-X-SEED
// (OMPL seeds its RNG once per process, so a run's plan depends only on its own arguments and
// --jobs changes nothing but the timing). Its report.json gives the numbers; we add its wall and
// CPU time and, with --execute, the physics verdict of `tangle execute`.
//   tangle-bench [--problems takeout,flipreinsert,changehole,centerhook|all] [--runs N] [--seed S]
//                [--strategy lazy|eager|both] [--time-limit S] [--jobs J] [--execute] [--baselines]
//                --out DIR
// Writes DIR/results.json, DIR/results.csv, DIR/table.md, DIR/<problem>.log (OMPL benchmark log
// format, one experiment per file: ompl_benchmark_statistics parses it), DIR/times.png and
// DIR/times.svg (bench/plot_times.py). Prints the table on stdout; progress on stderr.
// Exit codes: 0 the benchmark ran (failed runs are results, shown in the table), 2 bad input,
// 3 internal error (e.g. the tangle binary is missing).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/machine.hpp"
#include "bench/results.hpp"
#include "bench/runner.hpp"
#include "bench/text.hpp"
#include "bench/writers.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tangle::bench;

const std::vector<std::string> kAllProblems{"takeout", "flipreinsert", "changehole", "centerhook"};

[[noreturn]] void badInput(const std::string& msg) { throw tangle::InputError("command line", "", msg); }

Options parse(int argc, char** argv) {
  Options o;
  CLI::App app{"tangle-bench: the paper's Table I, measured (one `tangle solve` process per run)"};
  app.add_option("--problems", o.problems, "comma-separated: takeout,flipreinsert,changehole,centerhook or all")
      ->delimiter(',');
  app.add_option("--runs", o.runs, "runs (seeds) per problem and strategy");
  app.add_option("--seed", o.seed, "first seed (runs use seed, seed+1, ...)");
  app.add_option("--strategy", o.strategy, "lazy, eager or both");
  app.add_option("--time-limit", o.timeLimit, "seconds per solve (default: each scenario's)");
  app.add_option("--jobs", o.jobs, "solves run at a time (changes only the timing)");
  app.add_flag("--execute", o.execute, "also run `tangle execute` on every plan (physics verdict)");
  app.add_option("--grasp", o.grasp, "with --execute: friction or weld grasps in physics (docs/physics.md)")
      ->check(CLI::IsMember({"friction", "weld"}));
  app.add_flag("--baselines", o.baselines, "also run bench_ring (level 1 against OMPL planners from scratch)");
  app.add_option("--out", o.out, "output folder")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    std::exit(0);
  }
  std::vector<std::string> problems;
  for (const auto& p : o.problems) {
    if (p == "all") {
      for (const auto& a : kAllProblems)
        if (std::find(problems.begin(), problems.end(), a) == problems.end()) problems.push_back(a);
      continue;
    }
    if (std::find(kAllProblems.begin(), kAllProblems.end(), p) == kAllProblems.end())
      badInput("--problems: unknown problem '" + p + "' (expected takeout, flipreinsert, changehole, centerhook or all)");
    if (std::find(problems.begin(), problems.end(), p) == problems.end()) problems.push_back(p);
  }
  if (problems.empty()) badInput("--problems: no problem given");
  o.problems = problems;
  if (o.runs < 1) badInput("--runs: must be at least 1, not " + std::to_string(o.runs));
  if (o.jobs < 1) badInput("--jobs: must be at least 1, not " + std::to_string(o.jobs));
  if (o.seed < 1 || o.seed > (~0ull >> 2)) badInput("--seed: must be a positive integer");
  if (app.count("--time-limit") && !(o.timeLimit > 0 && std::isfinite(o.timeLimit)))
    badInput("--time-limit: must be a positive number of seconds, not " + fmt("%g", o.timeLimit));
  if (o.strategy != "lazy" && o.strategy != "eager" && o.strategy != "both")
    badInput("--strategy: must be lazy, eager or both, not '" + o.strategy + "'");
  return o;
}

// The run list: every problem x strategy x seed, each in its own folder below out/runs.
std::vector<RunSpec> runList(const Options& o, const std::string& out) {
  std::vector<RunSpec> runs;
  for (const auto& p : o.problems) {
    const std::string scenario = tangle::sim::sourcePath("scenarios/" + p + ".yaml");
    const tangle::planner::Scenario s = tangle::planner::loadScenario(scenario);
    for (const auto& strategy : strategiesOf(o))
      for (int i = 0; i < o.runs; ++i) {
        RunSpec r;
        r.problem = p;
        r.problemName = tangle::planner::problemName(s.problem);
        r.strategy = strategy;
        r.scenario = scenario;
        r.scenarioTimeLimit = s.timeLimit;
        r.seed = o.seed + static_cast<std::uint64_t>(i);
        r.name = p + "-" + strategy + "-" + std::to_string(r.seed);
        r.dir = out + "/runs/" + r.name;
        runs.push_back(std::move(r));
      }
  }
  return runs;
}

int bench(int argc, char** argv) {
  BenchResults b;
  b.options = parse(argc, argv);
  const Options& o = b.options;
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string tangle = (self.parent_path() / "tangle").string();
  if (::access(tangle.c_str(), X_OK) != 0) throw std::runtime_error("no tangle binary next to tangle-bench: " + tangle);
  fs::create_directories(fs::path(o.out) / "runs");
  b.outDir = fs::absolute(o.out).lexically_normal().string();
  for (int i = 0; i < argc; ++i) {
    b.commandLine += (i ? " " : "") + std::string(argv[i]);
    b.command.push_back(argv[i]);
  }
  b.machine = probeMachine();
  b.executeAvailable = o.execute && executeAvailable(tangle, b.outDir);

  const std::vector<RunSpec> specs = runList(o, b.outDir);
  std::fprintf(stderr, "tangle-bench: %zu runs (%zu problem(s) x %zu strateg%s x %d seeds from %llu), %d at a time -> %s\n",
               specs.size(), o.problems.size(), strategiesOf(o).size(), strategiesOf(o).size() == 1 ? "y" : "ies",
               o.runs, static_cast<unsigned long long>(o.seed), o.jobs, b.outDir.c_str());
  b.runs = runAll(specs, o, tangle, b.executeAvailable, b.benchSeconds);
  b.machine.loadEnd = loadAverage();
  if (o.baselines) {
    b.baselines = runBaselines(o, (self.parent_path() / "bench_ring").string(), b.outDir);
    if (b.baselines.is_object()) b.baselineTable = b.baselines.value("table", std::string());
  }
  const std::string table = writeOutputs(b, b.outDir);
  std::fputs(table.c_str(), stdout);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return bench(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tangle-bench: command line: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const tangle::InputError& e) {
    std::fprintf(stderr, "tangle-bench: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tangle-bench: internal error: %s\n", oneLine(e.what()).c_str());
    return 3;
  }
}
