// tangle-bench's writers (bench/writers.hpp) on results read back from disk: a benchmark's
// results.json holds everything its outputs are made of, so the table, the CSV, the OMPL logs
// and results.json itself come out the same from the file as from the runs (what `merge` of
// sharded runs will rely on). Made-up runs: no child process is started.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "bench/results.hpp"
#include "bench/stats.hpp"
#include "bench/text.hpp"
#include "bench/writers.hpp"
#include "sim/error.hpp"

namespace fs = std::filesystem;
using namespace tangle::bench;

namespace {

RunResult run(const std::string& out, const std::string& problem, const std::string& name, std::uint64_t seed,
              bool solved, double seconds) {
  RunResult r;
  r.problem = problem;
  r.problemName = name;
  r.strategy = "lazy";
  r.scenario = "/src/scenarios/" + problem + ".yaml";
  r.scenarioTimeLimit = 30;
  r.seed = seed;
  r.name = problem + "-lazy-" + std::to_string(seed);
  r.dir = out + "/runs/" + r.name;
  r.report = true;
  r.success = solved;
  r.exitCode = solved ? 0 : 1;
  r.failedPhase = solved ? "" : "grasp_search";
  r.failure = solved ? "" : "dead end: no hand-off found after path step 12 (joint-space jump)";
  r.wall = seconds + 0.1;
  r.cpu = 1.7 * seconds;
  r.solve.time = {seconds, 0.001, seconds / 3, seconds / 4, 0.05, 0.12};
  r.solve.graspSwitches = solved ? 2 : 0;
  r.solve.armPlanningCalls = 6;
  r.solve.graspsEvaluated = 96;
  r.solve.backtracks = solved ? 0 : 3;
  r.solve.samples = solved ? 4321 : 0;
  r.solve.motionSeconds = solved ? 31.25 : 0;
  r.executed = solved;
  r.physicsPassed = solved && seed != 2;
  r.execExitCode = r.physicsPassed ? 0 : 1;
  r.execWall = 2.5;
  if (r.executed && !r.physicsPassed) r.physicsReasons = {"final ring position 6.1 mm from the goal (max 5.00 mm)"};
  return r;
}

BenchResults made(const std::string& out) {
  BenchResults b;
  b.outDir = out;
  b.command = {"tangle-bench", "--problems", "takeout,changehole", "--runs", "3", "--execute", "--out", out};
  for (const auto& a : b.command) b.commandLine += (b.commandLine.empty() ? "" : " ") + a;
  b.machine.cpu = "Test CPU";
  b.machine.cores = 2;
  b.machine.mujoco = "2.2.2";
  b.machine.ompl = "1.5.2";
  b.machine.date = "2026-12-15T00:00:00Z";
  b.machine.loadStart = "1.00 1.00 1.00";
  b.machine.loadEnd = "2.00 1.50 1.00";
  b.options.problems = {"takeout", "changehole"};
  b.options.runs = 3;
  b.options.execute = true;
  b.options.out = out;
  b.executeAvailable = true;
  b.benchSeconds = 12.5;
  for (std::uint64_t s = 1; s <= 3; ++s) b.runs.push_back(run(out, "takeout", "TakeOut", s, true, 0.4 + 0.1 * s));
  for (std::uint64_t s = 1; s <= 3; ++s) b.runs.push_back(run(out, "changehole", "ChangeHole", s, s != 3, 0.6 * s));
  return b;
}

}  // namespace

TEST(BenchWriters, ResultsReadBackGiveTheSameOutputs) {
  const fs::path dir = fs::temp_directory_path() / ("tangle_bench_writers_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const BenchResults b = made(dir.string());
  writeFile(dir / "results.json", resultsJson(b).dump(1) + "\n");
  const BenchResults back = readResults((dir / "results.json").string());
  ASSERT_EQ(back.runs.size(), b.runs.size());
  EXPECT_EQ(back.outDir, dir.lexically_normal().string());
  EXPECT_EQ(markdownTable(back), markdownTable(b));
  EXPECT_EQ(csv(back), csv(b));
  EXPECT_EQ(omplLog(back, "takeout"), omplLog(b, "takeout"));
  EXPECT_EQ(omplLog(back, "changehole"), omplLog(b, "changehole"));
  EXPECT_EQ(resultsJson(back), resultsJson(b));
  // The table is about these runs: 3/3 and 2/3 solved, one physics failure, the failed run listed.
  const std::string table = markdownTable(b);
  EXPECT_NE(table.find("| TakeOut | lazy | 3 | 3/3 (100 %) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| ChangeHole | lazy | 3 | 2/3 (67 %) |"), std::string::npos) << table;
  EXPECT_NE(table.find("- ChangeHole lazy seed 3: grasp_search: dead end"), std::string::npos) << table;
  EXPECT_NE(table.find("Physics failures"), std::string::npos) << table;
  fs::remove_all(dir);
}

TEST(BenchWriters, StatisticsOfAGroup) {
  const Stats s = stats({3.0, 1.0, 2.0, 4.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.stddev, 1.2909944487358056, 1e-15);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_TRUE(std::isnan(stats({1.0}).stddev));  // undefined for one run, not 0
  const BenchResults b = made("/tmp/x");
  const auto gs = groups(b.runs, b.options);
  ASSERT_EQ(gs.size(), 2u);
  EXPECT_EQ(gs[1].problem, "changehole");
  EXPECT_EQ(gs[1].all.size(), 3u);
  EXPECT_EQ(gs[1].ok.size(), 2u);
  EXPECT_DOUBLE_EQ(solveTimes(gs[1]).mean, 0.9);
}

TEST(BenchWriters, ABrokenResultsFileNamesTheField) {
  const fs::path dir = fs::temp_directory_path() / ("tangle_bench_writers_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  nlohmann::json j = resultsJson(made(dir.string()));
  j["runs"][1].erase("wall_time");
  writeFile(dir / "results.json", j.dump());
  try {
    readResults((dir / "results.json").string());
    ADD_FAILURE() << "accepted a run without its wall time";
  } catch (const tangle::InputError& e) {
    EXPECT_EQ(e.field(), "runs[1].wall_time") << e.what();
  }
  fs::remove_all(dir);
}
