// tangle-bench's writers (bench/writers.hpp) on results read back from disk: a benchmark's
// results.json holds everything its outputs are made of, so the table, the CSV, the OMPL logs
// and results.json itself come out the same from the file as from the runs (what `merge` of
// sharded runs will rely on). Made-up runs: no child process is started.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <tuple>

#include "bench/campaign.hpp"
#include "bench/merge.hpp"
#include "bench/results.hpp"
#include "bench/slurm.hpp"
#include "bench/stats.hpp"
#include "bench/text.hpp"
#include "bench/writers.hpp"
#include "sim/error.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace tangle::bench;
using testutil::slurp;

namespace {

RunResult run(const std::string& out, const std::string& problem, const std::string& name, std::uint64_t seed,
              bool solved, double seconds) {
  RunResult r;
  r.problem = problem;
  r.problemName = name;
  r.family = name;
  r.builtin = true;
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
  b.options.inputs = b.options.problems = {"takeout", "changehole"};
  for (const auto& [key, name] : {std::pair{"takeout", "TakeOut"}, {"changehole", "ChangeHole"}}) {
    ScenarioEntry e;
    e.key = key;
    e.name = e.family = name;
    e.path = std::string("/src/scenarios/") + key + ".yaml";
    e.sha256 = sha256Hex(e.path);  // any 64 hex digits
    e.builtin = true;
    b.scenarios.push_back(e);
  }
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

// --grasp friction,weld: a physics column per grasp mode, each counted from its own verdicts, and
// the modes survive results.json.
TEST(BenchWriters, AColumnPerGraspMode) {
  const fs::path dir = fs::temp_directory_path() / ("tangle_bench_modes_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  BenchResults b = made(dir.string());
  b.options.grasp = "friction,weld";
  EXPECT_EQ(graspModesOf(b.options), (std::vector<std::string>{"friction", "weld"}));
  for (RunResult& r : b.runs) {
    if (!r.executed) continue;
    r.modes.push_back({"friction", r.physicsPassed, r.execExitCode, r.execWall, r.physicsReasons});
    // weld fails TakeOut seed 3 only
    const bool weldPassed = !(r.problem == "takeout" && r.seed == 3);
    r.modes.push_back({"weld", weldPassed, weldPassed ? 0 : 1, 2.0,
                       weldPassed ? std::vector<std::string>{} : std::vector<std::string>{"grasp without contact: right gripper"}});
  }
  writeFile(dir / "results.json", resultsJson(b).dump(1) + "\n");
  const BenchResults back = readResults((dir / "results.json").string());
  EXPECT_EQ(back.options.grasp, "friction,weld");
  EXPECT_EQ(markdownTable(back), markdownTable(b));
  EXPECT_EQ(resultsJson(back), resultsJson(b));
  const std::string table = markdownTable(b);
  EXPECT_NE(table.find("| physics passed (friction) | physics passed (weld) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 2/3 | 2/3 |"), std::string::npos) << table;  // TakeOut: friction fails seed 2, weld seed 3
  EXPECT_NE(table.find("| 1/3 (2 executed) | 2/3 (2 executed) |"), std::string::npos) << table;  // ChangeHole
  EXPECT_NE(table.find("- TakeOut lazy seed 3 (weld): grasp without contact"), std::string::npos) << table;
  b.options.grasp = "weld,,weld";
  EXPECT_EQ(graspModesOf(b.options), (std::vector<std::string>{"weld"}));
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

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tangle_bench_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The runs of shard k/n of `full` as `tangle-bench --shard k/n --out dir` leaves them: shard.json
// and a folder per run (holding a plan.json that names the run).
void writeShard(const BenchResults& full, int k, int n, const fs::path& dir, const std::string& host) {
  BenchResults s = full;
  s.outDir = dir.string();
  s.runs.clear();
  s.machine.hostname = host;
  s.shard = {{"index", k}, {"count", n}, {"runs_total", full.runs.size()}};
  for (std::size_t i : tangle::slurm::shardPositions(full.runs.size(), {k, n})) {
    RunResult r = full.runs[i];
    r.dir = (dir / "runs" / r.name).string();
    r.host = host;
    fs::create_directories(r.dir);
    writeFile(fs::path(r.dir) / "plan.json", "{\"run\": \"" + r.name + "\"}\n");
    s.runs.push_back(r);
  }
  writeFile(dir / "shard.json", resultsJson(s).dump(1) + "\n");
}

std::vector<std::string> writeShards(const BenchResults& full, int n, const fs::path& root) {
  std::vector<std::string> dirs;
  for (int k = 1; k <= n; ++k) {
    const fs::path dir = root / fs::path("s").concat(std::to_string(k));
    writeShard(full, k, n, dir, std::string("node").append(std::to_string(k)));
    dirs.push_back(dir.string());
  }
  return dirs;
}

// The merge's error: where (the shard file) and the field.
std::pair<std::string, std::string> mergeError(const std::vector<std::string>& dirs, const fs::path& out) {
  try {
    mergeShards(dirs, out.string());
  } catch (const tangle::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return {e.where(), e.field() + " | " + what};
  }
  return {"", "merged"};
}

}  // namespace

// Shards merged (given in any order) make exactly the outputs of the one run they came from:
// same table, CSV, OMPL logs and results.json apart from the fields of where and how they ran.
TEST(BenchMerge, ShardsMakeTheOneRunOutputs) {
  const fs::path root = scratch("merge");
  const BenchResults full = made((root / "m").string());
  std::vector<std::string> dirs = writeShards(full, 4, root);
  std::swap(dirs[0], dirs[2]);
  const BenchResults m = mergeShards(dirs, (root / "m").string());
  ASSERT_EQ(m.runs.size(), full.runs.size());
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    EXPECT_EQ(m.runs[i].name, full.runs[i].name) << i;
    EXPECT_EQ(m.runs[i].dir, full.runs[i].dir) << i;
    EXPECT_EQ(slurp(fs::path(m.runs[i].dir) / "plan.json"), "{\"run\": \"" + m.runs[i].name + "\"}\n");
  }
  EXPECT_EQ(m.machine.hostname, "node1, node2, node3, node4");
  EXPECT_EQ(m.runs[1].host, "node2");  // each run keeps where it ran
  ASSERT_TRUE(m.merged.is_array());
  EXPECT_EQ(m.merged.size(), 4u);
  EXPECT_DOUBLE_EQ(m.benchSeconds, 4 * full.benchSeconds);
  BenchResults same = m;  // the fields that say where and how it ran, as the one run had them
  same.machine = full.machine;
  same.benchSeconds = full.benchSeconds;
  same.merged = nullptr;
  same.command = full.command;
  same.commandLine = full.commandLine;
  for (std::size_t i = 0; i < same.runs.size(); ++i) same.runs[i].host = full.runs[i].host;
  EXPECT_EQ(markdownTable(same), markdownTable(full));
  EXPECT_EQ(csv(same), csv(full));
  for (const char* p : {"takeout", "changehole"}) EXPECT_EQ(omplLog(same, p), omplLog(full, p)) << p;
  EXPECT_EQ(resultsJson(same), resultsJson(full));
  fs::remove_all(root);
}

TEST(BenchMerge, RefusesShardsOfAnotherCampaignAndListsMissingRuns) {
  const fs::path root = scratch("merge_bad");
  const BenchResults full = made((root / "m").string());
  const std::vector<std::string> dirs = writeShards(full, 3, root);
  const std::string s2 = shardFile(dirs[1]);
  const auto redoShard2 = [&](const std::function<void(BenchResults&)>& change) {
    BenchResults other = full;
    change(other);
    writeShard(other, 2, 3, dirs[1], "node2");
  };
  redoShard2([](BenchResults& b) { b.machine.commit = "0123456789abcdef0123456789abcdef01234567"; });
  EXPECT_EQ(mergeError(dirs, root / "m").first, s2);
  EXPECT_EQ(mergeError(dirs, root / "m").second.rfind("machine.git_commit | ", 0), 0u) << mergeError(dirs, root / "m").second;
  redoShard2([](BenchResults& b) { b.options.timeLimit = 5; });
  EXPECT_EQ(mergeError(dirs, root / "m").second.rfind("options.time_limit | ", 0), 0u) << mergeError(dirs, root / "m").second;
  redoShard2([](BenchResults& b) { b.scenarios[1].sha256 = sha256Hex("another file"); });
  const auto [where, why] = mergeError(dirs, root / "m");
  EXPECT_EQ(where, s2);
  EXPECT_EQ(why.rfind("scenarios[1].sha256 | ", 0), 0u) << why;
  redoShard2([](BenchResults&) {});
  EXPECT_EQ(mergeError(dirs, root / "m").second, "merged");

  // Missing: shard 2 of 3 not given (the runs at positions 1 and 4).
  const auto [w, missing] = mergeError({dirs[0], dirs[2]}, root / "m");
  EXPECT_NE(missing.find("2 of 6 runs missing (shards not given: 2 of 3): takeout-lazy-2 (shard 2), changehole-lazy-2 (shard 2)"),
            std::string::npos)
      << missing;
  EXPECT_EQ(mergeError({dirs[0], dirs[1], dirs[0], dirs[2]}, root / "m").second.rfind("shard.index | ", 0), 0u);
  // A run folder gone from a shard is named.
  fs::remove_all(fs::path(dirs[2]) / "runs" / "takeout-lazy-3");
  EXPECT_NE(mergeError(dirs, root / "m").second.find("run takeout-lazy-3: its folder"), std::string::npos);
  fs::remove_all(root);
}

TEST(BenchCampaign, Sha256OfKnownMessages) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

namespace {

// A copy of a shipped scenario whose model and roadmap paths are absolute, so it loads anywhere.
void scenarioCopy(const std::string& builtin, const fs::path& to) {
  std::string text = slurp(fs::path(TANGLE_SOURCE_DIR) / "scenarios" / (builtin + ".yaml"));
  const std::string src = TANGLE_SOURCE_DIR;
  for (const auto& [from, into] : {std::pair<std::string, std::string>{"../models/", src + "/models/"},
                                   {"roadmaps/", src + "/scenarios/roadmaps/"}})
    for (auto at = text.find(": " + from); at != std::string::npos; at = text.find(": " + from, at + 1))
      text.replace(at + 2, from.size(), into);
  fs::create_directories(to.parent_path());
  writeFile(to, text);
}

std::string inputError(const std::vector<std::string>& inputs) {
  try {
    resolveScenarios(inputs);
  } catch (const tangle::InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

// --problems: built-in names, files and folders; family = the folder, name = the file stem.
TEST(BenchCampaign, ScenarioFilesAndFolders) {
  const fs::path root = scratch("scenarios");
  scenarioCopy("changehole", root / "inst" / "changehole" / "changehole-2.yaml");
  scenarioCopy("changehole", root / "inst" / "changehole" / "changehole-1.yaml");
  scenarioCopy("takeout", root / "inst" / "takeout" / "takeout-1.yaml");
  scenarioCopy("takeout", root / "one" / "mine.yaml");
  testutil::writeFile(root / "inst" / "changehole" / "notes.txt", "not a scenario\n");
  const auto list = resolveScenarios({"takeout", (root / "inst").string(), (root / "one" / "mine.yaml").string(),
                                      (root / "inst" / "takeout" / "takeout-1.yaml").string(),
                                      std::string(TANGLE_SOURCE_DIR) + "/scenarios/takeout.yaml"});
  ASSERT_EQ(list.size(), 5u);
  const std::vector<std::tuple<std::string, std::string, bool>> want{{"takeout", "TakeOut", true},
                                                                     {"changehole-1", "changehole", false},
                                                                     {"changehole-2", "changehole", false},
                                                                     {"takeout-1", "takeout", false},
                                                                     {"mine", "one", false}};
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i].key, std::get<0>(want[i])) << i;
    EXPECT_EQ(list[i].family, std::get<1>(want[i])) << i;
    EXPECT_EQ(list[i].builtin, std::get<2>(want[i])) << i;
    EXPECT_EQ(list[i].sha256, fileSha256(list[i].path)) << i;
    EXPECT_TRUE(fs::path(list[i].path).is_absolute());
  }
  EXPECT_EQ(list[1].name, "changehole-1");
  EXPECT_EQ(list[0].name, "TakeOut");
  EXPECT_EQ(list[1].sha256, list[2].sha256);  // same bytes
  EXPECT_NE(list[1].sha256, list[3].sha256);
  Options o;
  o.runs = 2;
  o.strategy = "both";
  const auto runs = runList(o, list, "/out");
  ASSERT_EQ(runs.size(), 20u);
  EXPECT_EQ(runs[4].name, "changehole-1-lazy-1");
  EXPECT_EQ(runs[4].dir, "/out/runs/changehole-1-lazy-1");
  EXPECT_EQ(runs[7].name, "changehole-1-eager-2");
  EXPECT_EQ(runs[7].family, "changehole");

  // Bad inputs: one line naming the file, before anything runs.
  fs::create_directories(root / "bad");
  testutil::writeFile(root / "bad" / "x.yaml", "name: x\nproblem: TakeOut\nring: {start: [1, 2\n");
  std::string e = inputError({(root / "bad").string()});
  EXPECT_EQ(e.rfind((root / "bad" / "x.yaml").string() + ": ", 0), 0u) << e;
  scenarioCopy("takeout", root / "dup" / "a" / "same.yaml");
  scenarioCopy("changehole", root / "dup" / "b" / "same.yaml");
  e = inputError({(root / "dup").string()});
  EXPECT_EQ(e.rfind((root / "dup" / "b" / "same.yaml").string() + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("scenario name 'same' is also that of " + (root / "dup" / "a" / "same.yaml").string()), std::string::npos) << e;
  fs::create_directories(root / "empty");
  EXPECT_NE(inputError({(root / "empty").string()}).find("no scenario file"), std::string::npos);
  EXPECT_NE(inputError({(root / "inst" / "changehole" / "notes.txt").string()}).find("not a scenario file"), std::string::npos);
  EXPECT_NE(inputError({"takeot"}).find("takeot: no such problem"), std::string::npos);
  for (const auto& msg : {inputError({(root / "empty").string()}), inputError({"takeot"})})
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  fs::remove_all(root);
}
