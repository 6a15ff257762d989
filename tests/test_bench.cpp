// tangle-bench end to end (ctest -L bench): two problems x 2 seeds with 2 jobs, then the same with
// 1 job. Checks results.json / results.csv carry every run and field, the OMPL benchmark logs
// convert with ompl_benchmark_statistics into an SQLite database that holds the runs, the box
// plots exist and are real, that --jobs changes no plan.json by a single byte, that three shards
// merged give the same outputs as the one run (timings and machine fields aside), and that
// scenario files and folders are benchmarked like the built-in problems.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>
#include "bench/results.hpp"
#include "bench/writers.hpp"
#include "tests/bench_compare.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using testutil::slurp;

const std::string kBench = std::string(TANGLE_BUILD_DIR) + "/bin/tangle-bench";

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Debian's interpreter: ompl-demos and python3-matplotlib are installed for it.
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

std::string statisticsScript() {
  for (const char* p : {"/usr/share/ompl/demos/ompl_benchmark_statistics.py", "/usr/share/ompl/ompl_benchmark_statistics.py",
                        "/usr/bin/ompl_benchmark_statistics"})
    if (fs::exists(p)) return p;
  return "";
}

fs::path tmpRoot() {
  const fs::path d = fs::temp_directory_path() / ("tangle_bench_test_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::vector<std::string> kProblems{"takeout", "changehole"};

}  // namespace

TEST(Bench, TwoProblemsTwoSeedsAllOutputs) {
  const fs::path root = tmpRoot(), a = root / "j2", b = root / "j1";
  const std::string args = " --problems takeout,changehole --runs 2 --seed 3 ";
  ASSERT_EQ(sh(kBench + args + "--jobs 2 --out " + a.string() + " > " + root.string() + "/j2.out 2> " + root.string() + "/j2.err"), 0)
      << slurp(root / "j2.err");
  ASSERT_EQ(sh(kBench + args + "--jobs 1 --out " + b.string() + " > " + root.string() + "/j1.out 2> " + root.string() + "/j1.err"), 0)
      << slurp(root / "j1.err");

  // The printed table: Table I layout with the paper's columns and the machine line.
  const std::string table = slurp(root / "j2.out");
  EXPECT_NE(table.find("paper (their hardware, MoveIt!)"), std::string::npos) << table;
  EXPECT_NE(table.find("| TakeOut | lazy | 2 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| ChangeHole | lazy | 2 |"), std::string::npos) << table;
  EXPECT_NE(table.find("Machine: "), std::string::npos) << table;
  // Each row's (total - set-up) / recheck ratio: a number of times, not "-", when runs solved.
  EXPECT_TRUE(std::regex_search(table, std::regex(R"(\| TakeOut \| lazy \| 2 \|[^\n]*\| [0-9]+x \|)"))) << table;
  EXPECT_EQ(table, slurp(a / "table.md"));
  // Not a terminal: one plain progress line per run.
  EXPECT_TRUE(std::regex_search(slurp(root / "j2.err"), std::regex(R"(\[4/4\] \w+ lazy seed \d: ok [0-9.]+ s)")))
      << slurp(root / "j2.err");

  // results.json: machine, command line, 2 runs per problem with every field.
  const json res = json::parse(slurp(a / "results.json"));
  for (const char* k : {"cpu", "cores", "mujoco", "ompl", "git_commit", "date"}) EXPECT_TRUE(res["machine"].contains(k)) << k;
  EXPECT_EQ(res["machine"]["mujoco"], "2.2.2");
  EXPECT_EQ(res["machine"]["ompl"], "1.5.2");
  EXPECT_NE(res["command_line"].get<std::string>().find("--jobs 2"), std::string::npos);
  ASSERT_EQ(res["runs"].size(), 4u);
  for (const auto& p : kProblems) {
    int n = 0;
    for (const auto& r : res["runs"]) n += r["problem"] == p;
    EXPECT_EQ(n, 2) << p;
  }
  for (const auto& r : res["runs"]) {
    for (const char* k : {"problem", "strategy", "seed", "success", "failure", "failed_phase", "time", "wall_time",
                          "grasp_switches", "arm_planning_calls", "grasps_evaluated", "backtracks", "samples",
                          "motion_seconds", "physics"})
      EXPECT_TRUE(r.contains(k)) << k << " missing in " << r.dump();
    for (const char* k : {"total", "ring_planning", "grasp_search", "arm_planning", "simplification"})
      EXPECT_TRUE(r["time"].contains(k)) << k;
    EXPECT_TRUE(r["success"].get<bool>()) << r.dump();
    EXPECT_GT(r["time"]["total"].get<double>(), 0);
    EXPECT_GE(r["wall_time"].get<double>(), r["time"]["total"].get<double>());
    EXPECT_GT(r["arm_planning_calls"].get<int>(), 0);
    EXPECT_GT(r["time"]["recheck"].get<double>(), 0) << r.dump();
  }
  for (const auto& g : res["summary"]) {
    const double ratio = g["planning_over_recheck_median"].get<double>();
    EXPECT_GT(ratio, 1) << g.dump();  // planning checks each of its plan's samples at least once
  }

  // results.csv: a header and one row per run.
  {
    std::istringstream csv(slurp(a / "results.csv"));
    std::string header, line;
    std::getline(csv, header);
    EXPECT_EQ(header.rfind("problem,strategy,seed,success,", 0), 0u) << header;
    EXPECT_NE(header.find("time_total"), std::string::npos);
    EXPECT_NE(header.find("arm_planning_calls"), std::string::npos);
    int rows = 0;
    while (std::getline(csv, line))
      if (!line.empty()) {
        ++rows;
        EXPECT_TRUE(std::regex_search(line, std::regex("^(takeout|changehole),lazy,[34],1,"))) << line;
      }
    EXPECT_EQ(rows, 4);
  }

  // OMPL benchmark logs -> SQLite via ompl_benchmark_statistics.
  const std::string script = statisticsScript();
  if (script.empty()) {
    std::printf("ompl_benchmark_statistics not installed (Debian: ompl-demos): OMPL-log check skipped\n");
  } else {
    const fs::path db = a / "x.db";
    // DIR/*.log, as docs/benchmark.md says: only OMPL logs sit there (tool logs are in DIR/logs).
    ASSERT_EQ(sh(python() + " " + script + " " + a.string() + "/*.log -d " + db.string() + " > " + root.string() +
                 "/stats.log 2>&1"),
              0)
        << slurp(root / "stats.log");
    const std::string q =
        "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); "
        "[print(*r) for r in c.execute('SELECT e.name, p.name, COUNT(*), SUM(r.solved), MIN(r.time) > 0, "
        "SUM(r.arm_planning_calls) > 0 FROM runs r JOIN experiments e ON e.id = r.experimentid "
        "JOIN plannerConfigs p ON p.id = r.plannerid GROUP BY e.name, p.name ORDER BY e.name')]";
    ASSERT_EQ(sh(python() + " -c \"" + q + "\" " + db.string() + " > " + root.string() + "/db.txt 2>&1"), 0)
        << slurp(root / "db.txt");
    EXPECT_EQ(slurp(root / "db.txt"), "ChangeHole tangle-lazy 2 2 1 1\nTakeOut tangle-lazy 2 2 1 1\n");
  }

  // Box plots: a real PNG and an SVG with one box per problem.
  if (!fs::exists(a / "times.png")) {
    std::printf("no plots (matplotlib missing?): %s\n", slurp(a / "logs" / "plot.log").c_str());
  } else {
    const std::string png = slurp(a / "times.png");
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_GT(png.size(), 5000u);
    const std::string svg = slurp(a / "times.svg");
    std::size_t boxes = 0;
    for (std::size_t at = svg.find("id=\"box-"); at != std::string::npos; at = svg.find("id=\"box-", at + 1)) ++boxes;
    EXPECT_GE(boxes, 2u);
    EXPECT_NE(svg.find("id=\"box-takeout-lazy\""), std::string::npos);
    EXPECT_NE(svg.find("<path"), std::string::npos);
  }

  // The writers give the same outputs from results.json read back (what merging shards needs).
  {
    const tangle::bench::BenchResults back = tangle::bench::readResults((a / "results.json").string());
    EXPECT_EQ(tangle::bench::markdownTable(back), slurp(a / "table.md"));
    EXPECT_EQ(tangle::bench::csv(back), slurp(a / "results.csv"));
    EXPECT_EQ(tangle::bench::omplLog(back, "takeout"), slurp(a / "takeout.log"));
    EXPECT_EQ(tangle::bench::resultsJson(back).dump(1) + "\n", slurp(a / "results.json"));
  }

  // --jobs changes nothing but the timing: every plan.json byte-identical.
  for (const auto& p : kProblems)
    for (int seed : {3, 4}) {
      const std::string run = "runs/" + p + "-lazy-" + std::to_string(seed) + "/plan.json";
      const std::string pa = slurp(a / run), pb = slurp(b / run);
      EXPECT_FALSE(pa.empty()) << run;
      EXPECT_TRUE(pa == pb) << run << " differs between --jobs 2 and --jobs 1";
    }

  // Three shards (their runs one at a time, in any order) merged: the outputs of the one run.
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path s = root / ("shard" + std::to_string(k));
    ASSERT_EQ(sh(kBench + args + "--jobs 2 --shard " + std::to_string(k) + "/3 --out " + s.string() + " > " +
                 root.string() + "/shard.out 2> " + root.string() + "/shard.err"),
              0)
        << slurp(root / "shard.err");
    EXPECT_FALSE(fs::exists(s / "table.md"));  // a shard's part alone is no table
    shards += " " + s.string();
  }
  const fs::path m = root / "merged";
  ASSERT_EQ(sh(kBench + " merge" + shards + " --out " + m.string() + " > " + root.string() + "/merge.out 2> " +
               root.string() + "/merge.err"),
            0)
      << slurp(root / "merge.err");
  EXPECT_EQ(slurp(root / "merge.out"), slurp(m / "table.md"));
  EXPECT_EQ(benchcompare::results(m), benchcompare::results(a));
  EXPECT_EQ(benchcompare::table(m), benchcompare::table(a));
  EXPECT_EQ(benchcompare::csv(m), benchcompare::csv(a));
  for (const auto& p : kProblems) EXPECT_EQ(benchcompare::omplLog(m / (p + ".log")), benchcompare::omplLog(a / (p + ".log"))) << p;
  EXPECT_TRUE(fs::exists(m / "times.svg") == fs::exists(a / "times.svg"));
  for (const auto& p : kProblems)
    for (int seed : {3, 4}) {
      const std::string run = "runs/" + p + "-lazy-" + std::to_string(seed) + "/plan.json";
      EXPECT_TRUE(slurp(m / run) == slurp(a / run)) << run << " differs between the shards and the one run";
    }
  const json merged = json::parse(slurp(m / "results.json"));
  ASSERT_EQ(merged["merged"].size(), 3u);
  for (const auto& r : merged["runs"]) {
    EXPECT_EQ(r["commit"], merged["machine"]["git_commit"]);
    EXPECT_FALSE(r["host"].get<std::string>().empty());
    EXPECT_FALSE(r["cpu_model"].get<std::string>().empty());
  }
  // Merging refuses: a shard left out (its runs listed), a shard of other options.
  const auto mergeFails = [&](const std::string& dirs, const std::string& want) {
    const fs::path err = root / "merge-bad.err";
    EXPECT_EQ(sh(kBench + " merge" + dirs + " --out " + (root / "bad").string() + " > /dev/null 2> " + err.string()), 2) << dirs;
    const std::string text = slurp(err);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_NE(text.find(want), std::string::npos) << text;
  };
  mergeFails(" " + (root / "shard1").string() + " " + (root / "shard3").string(),
             "runs: 1 of 4 runs missing (shards not given: 2 of 3): takeout-lazy-4 (shard 2)");
  json other = json::parse(slurp(root / "shard2" / "shard.json"));
  other["options"]["execute"] = true;
  testutil::writeFile(root / "shard2" / "shard.json", other.dump());
  mergeFails(shards, (root / "shard2" / "shard.json").string() + ": options.execute: true here, false in ");
  if (!HasFailure()) fs::remove_all(root);
}

// Scenario files as inputs: a folder of two files is one family (one table row), each file its
// own problem (name = file stem, its own OMPL log); a bad file stops everything before any run.
TEST(Bench, ScenarioFolderIsOneFamily) {
  const fs::path root = tmpRoot(), fam = root / "inst" / "holes";
  fs::create_directories(fam);
  std::string text = slurp(fs::path(TANGLE_SOURCE_DIR) / "scenarios" / "changehole.yaml");
  const std::string src = TANGLE_SOURCE_DIR;
  text = std::regex_replace(text, std::regex(": \\.\\./models/"), ": " + src + "/models/");
  text = std::regex_replace(text, std::regex(": roadmaps/"), ": " + src + "/scenarios/roadmaps/");
  testutil::writeFile(fam / "holes-1.yaml", text);
  testutil::writeFile(fam / "holes-2.yaml", text);
  const fs::path out = root / "o";
  ASSERT_EQ(sh(kBench + " --problems " + (root / "inst").string() + " --runs 1 --seed 2 --out " + out.string() + " > " +
               root.string() + "/t.out 2> " + root.string() + "/t.err"),
            0)
      << slurp(root / "t.err");
  const std::string table = slurp(out / "table.md");
  EXPECT_NE(table.find("| holes (2 scenario files) | lazy | 2 | 2/2 (100 %) |"), std::string::npos) << table;
  EXPECT_EQ(table.find("85.6"), std::string::npos) << "a family of files is not the paper's problem: " << table;
  const json res = json::parse(slurp(out / "results.json"));
  ASSERT_EQ(res["runs"].size(), 2u);
  EXPECT_EQ(res["runs"][0]["problem_name"], "holes-1");
  EXPECT_EQ(res["runs"][1]["family"], "holes");
  EXPECT_EQ(res["scenarios"][0]["sha256"], res["scenarios"][1]["sha256"]);
  EXPECT_EQ(res["scenarios"][0]["sha256"].get<std::string>().size(), 64u);
  EXPECT_NE(slurp(out / "holes-2.log").find("Experiment holes-2\n"), std::string::npos);
  EXPECT_TRUE(res["runs"][0]["success"].get<bool>());
  // Same file content, same seed: the same plan (apart from the file it names).
  json p1 = json::parse(slurp(out / "runs/holes-1-lazy-2/plan.json")), p2 = json::parse(slurp(out / "runs/holes-2-lazy-2/plan.json"));
  EXPECT_EQ(p1["scenario"], (fam / "holes-1.yaml").string());
  p1.erase("scenario");
  p2.erase("scenario");
  EXPECT_TRUE(p1 == p2);

  testutil::writeFile(fam / "holes-3.yaml", "name: broken\nproblem: NoSuch\n");
  const fs::path out2 = root / "o2";
  EXPECT_EQ(sh(kBench + " --problems " + (root / "inst").string() + " --out " + out2.string() + " > /dev/null 2> " +
               root.string() + "/bad.err"),
            2);
  const std::string err = slurp(root / "bad.err");
  EXPECT_EQ(err.rfind("tangle-bench: " + (fam / "holes-3.yaml").string() + ": ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(out2 / "runs")) << "a run started before the inputs were checked";
  if (!HasFailure()) fs::remove_all(root);
}

// --support: every solve gets `tangle solve --support`, so TakeOut's hooked start is settled by
// physics (the run's report.json `supports.start`), and results.json and the table say so.
TEST(Bench, SupportIsPassedToEverySolve) {
  const fs::path root = tmpRoot(), out = root / "b";
  ASSERT_EQ(sh(kBench + " --problems takeout --runs 1 --support real,fixture --out " + out.string() + " > " +
               (root / "out").string() + " 2> " + (root / "err").string()),
            0)
      << slurp(root / "err");
  const json res = json::parse(slurp(out / "results.json"));
  EXPECT_EQ(res["options"]["support"], "real,fixture");
  ASSERT_EQ(res["runs"].size(), 1u);
  EXPECT_TRUE(res["runs"][0]["success"].get<bool>()) << res["runs"][0].dump();
  const fs::path run = out / "runs" / "takeout-lazy-1";
  const json report = json::parse(slurp(run / "report.json"));
  ASSERT_TRUE(report.contains("supports")) << report.dump();
  EXPECT_EQ(report["supports"]["start"]["support"], "card");
  EXPECT_FALSE(report["supports"].contains("goal"));
  EXPECT_NE(slurp(root / "out").find("Supports: `--support real,fixture`"), std::string::npos) << slurp(root / "out");
  fs::remove_all(root);
}

TEST(Bench, BadInputIsOneLineAndExit2) {
  const fs::path root = tmpRoot();
  for (const std::string bad : {"--problems takeout,nosuch", "--runs 0", "--time-limit -1", "--jobs 0", "--strategy fast",
                                "--shard 3/2", "--shard x", "--tasks 3", "--slurm --shard 1/2", "--slurm --time 1:2:3:4",
                                "--support sideways", "--support real,floor"}) {
    const fs::path err = root / "err.txt";
    EXPECT_EQ(sh(kBench + " " + bad + " --out " + (root / "o").string() + " > /dev/null 2> " + err.string()), 2) << bad;
    const std::string text = slurp(err);
    EXPECT_EQ(text.rfind("tangle-bench: ", 0), 0u) << bad << ": " << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << bad << ": " << text;
  }
  EXPECT_FALSE(fs::exists(root / "o" / "results.json"));
  fs::remove_all(root);
}
