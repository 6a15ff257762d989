// Replanning after a disturbance (docs/robustness.md): `tangle solve --execute --disturb ...`
// pushes the ring in the hand (a slip) or moves the card mid-run; the executor notices, replans
// from the current state (planner/manipulation/replan.cpp) and must still end at the goal in
// physics. DISABLED_Measure is the measurement behind the table in docs/robustness.md.
#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "planner/manipulation/replan.hpp"
#include "planner/manipulation/two_level.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "sim/executor.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string src(const std::string& rel) { return std::string(TANGLE_SOURCE_DIR) + "/" + rel; }

fs::path tmpDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tangle_replan_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

struct RunOutcome {
  int rc = -1;
  std::string log;
  json exec;
};

RunOutcome solveAndExecute(const std::string& problem, const std::string& disturb, const fs::path& out) {
  const std::string cmd = std::string(TANGLE_BINARY) + " solve " + src("scenarios/" + problem + ".yaml") +
                          " --seed 1 --out " + out.string() + " --execute " + disturb + " > " + out.string() +
                          ".log 2>&1";
  RunOutcome r;
  const int rc = std::system(cmd.c_str());
  r.rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream log(out.string() + ".log");
  r.log.assign(std::istreambuf_iterator<char>(log), {});
  std::ifstream ex(out / "execution.json");
  if (ex) r.exec = json::parse(ex);
  return r;
}

void expectRecovered(const RunOutcome& r, const std::string& what) {
  ASSERT_TRUE(r.exec.is_object()) << what << ": no execution.json\n" << r.log;
  EXPECT_EQ(r.rc, 0) << what << "\n" << r.log;
  EXPECT_TRUE(r.exec["passed"].get<bool>()) << what << "\n" << r.log;
  EXPECT_LE(r.exec["final_ring"]["position_error_m"].get<double>(), 0.005) << what;
  EXPECT_LE(r.exec["final_ring"]["angle_error_rad"].get<double>(), 0.05) << what;
  ASSERT_GE(r.exec["replans"].size(), 1u) << what << "\n" << r.log;
  EXPECT_TRUE(r.exec["replans"][0]["success"].get<bool>()) << what << "\n" << r.log;
  EXPECT_EQ(r.exec["disturbances"].size(), 1u) << what;
}

struct Case {
  std::string problem, disturb;
};

class RingSlip : public ::testing::TestWithParam<Case> {};

}  // namespace

// A ~1 cm slip of the ring in the hand at 40 % of the motion: replanned, still at the goal.
TEST_P(RingSlip, RecoversAndReachesTheGoal) {
  const Case c = GetParam();
  const fs::path out = tmpDir(c.problem);
  const RunOutcome r = solveAndExecute(c.problem, "--disturb " + c.disturb, out);
  expectRecovered(r, c.problem + " " + c.disturb);
  if (!HasFailure()) {
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}

INSTANTIATE_TEST_SUITE_P(AllProblems, RingSlip,
                         ::testing::Values(Case{"takeout", "frac=0.4,target=ring,dz=0.01"},
                                           Case{"flipreinsert", "frac=0.4,target=ring,dz=0.01"},
                                           Case{"changehole", "frac=0.4,target=ring,dz=0.01"},
                                           Case{"centerhook", "frac=0.4,target=ring,dz=0.01"}),
                         [](const auto& info) { return info.param.problem; });

// The card moves 1 cm mid-run: the world changed (and the goal with it); replanned.
TEST(CardShift, RecoversAndReachesTheMovedGoal) {
  const fs::path out = tmpDir("card");
  const RunOutcome r = solveAndExecute("flipreinsert", "--disturb frac=0.4,target=card,dy=0.01", out);
  expectRecovered(r, "flipreinsert card shift");
  if (!HasFailure()) {
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}

TEST(Disturbance, ParsesAndRejects) {
  const auto d = tangle::sim::parseDisturbance("t=4.5,target=ring,dx=0.01,dz=-0.002");
  EXPECT_DOUBLE_EQ(d.t, 4.5);
  EXPECT_EQ(d.target, tangle::sim::DisturbanceSpec::Target::Ring);
  EXPECT_DOUBLE_EQ(d.offset.x(), 0.01);
  EXPECT_DOUBLE_EQ(d.offset.y(), 0.0);
  EXPECT_DOUBLE_EQ(d.offset.z(), -0.002);
  const auto f = tangle::sim::parseDisturbance("frac=0.4,target=card,dy=0.01");
  EXPECT_LT(f.t, 0);
  EXPECT_DOUBLE_EQ(f.fraction, 0.4);
  EXPECT_EQ(f.target, tangle::sim::DisturbanceSpec::Target::Card);
  for (const char* bad : {"", "t=1", "target=ring", "t=x,target=ring", "t=1,target=cup", "t=1,target=ring,dw=1",
                          "t=-1,target=ring", "frac=2,target=ring", "t=1,target=ring,dx=0.5", "t=1,,target=ring"})
    EXPECT_THROW(tangle::sim::parseDisturbance(bad), tangle::InputError) << bad;
}

TEST(Disturbance, BadSpecIsExitCode2) {
  const fs::path out = tmpDir("bad");
  const std::string cmd = std::string(TANGLE_BINARY) + " solve " + src("scenarios/takeout.yaml") + " --out " +
                          out.string() + " --execute --disturb t=1,target=moon > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 2);
  fs::remove_all(out);
}

// Measurement (docs/robustness.md): per problem, solve once (seed 1), then N seeded ring slips of
// 1 cm (direction uniform on the sphere, time uniform in 20..70 % of the motion), each executed
// with replanning. TANGLE_REPLAN_RUNS (default 20), TANGLE_REPLAN_PROBLEMS (default all four).
TEST(Replan, DISABLED_Measure) {
  const int runs = std::getenv("TANGLE_REPLAN_RUNS") ? std::atoi(std::getenv("TANGLE_REPLAN_RUNS")) : 20;
  std::string list = std::getenv("TANGLE_REPLAN_PROBLEMS") ? std::getenv("TANGLE_REPLAN_PROBLEMS")
                                                           : "takeout,flipreinsert,changehole,centerhook";
  std::stringstream ss(list);
  std::string problem;
  std::printf("| problem | target | runs | replanned | reached the goal (passed) | replan success | median replan s | max replan s |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  while (std::getline(ss, problem, ',')) {
    const auto s = tangle::planner::loadScenario(src("scenarios/" + problem + ".yaml"));
    const fs::path out = tmpDir("measure_" + problem);
    fs::create_directories(out);
    ompl::RNG::setSeed(1);
    tangle::planner::SolveOptions o;
    o.seed = 1;
    o.savedSceneXml = (out / "scene.xml").string();
    const auto solved = tangle::planner::solveTwoLevel(s, o);
    ASSERT_TRUE(solved.success) << problem << ": " << solved.failure;
    const auto plan = tangle::planner::toPlan(solved, s, "lazy", 1);
    tangle::planner::SolveOptions ro = o;
    ro.timeLimit = 15;
    const auto replanner = tangle::planner::makeReplanner(s, ro);
    for (const char* target : {"ring", "card"}) {
      const bool card = std::string(target) == "card";
      const int n = card ? std::max(1, runs / 4) : runs;
      int replanned = 0, passed = 0, ok = 0, attempts = 0;
      std::vector<double> secs;
      for (int k = 1; k <= n; ++k) {
        std::mt19937_64 rng(static_cast<std::uint64_t>(k) * 7919u + (card ? 17u : 0u));
        std::uniform_real_distribution<double> uni(0, 1);
        std::normal_distribution<double> gauss;
        Eigen::Vector3d dir(gauss(rng), gauss(rng), gauss(rng));
        dir.normalize();
        tangle::sim::DisturbanceSpec ds;
        ds.t = -1;
        ds.fraction = 0.2 + 0.5 * uni(rng);
        ds.target = card ? tangle::sim::DisturbanceSpec::Target::Card : tangle::sim::DisturbanceSpec::Target::Ring;
        ds.offset = 0.01 * dir;
        tangle::sim::ExecOptions eo;
        eo.disturbances = {ds};
        eo.replanner = replanner;
        const auto r = tangle::sim::execute(plan, o.savedSceneXml, eo, nullptr);
        replanned += !r.replans.empty();
        passed += r.passed;
        for (const auto& x : r.replans) {
          ++attempts;
          ok += x.success;
          secs.push_back(x.seconds);
        }
        std::fprintf(stderr, "%s %s #%d frac %.2f dir (%.2f %.2f %.2f): %s, %zu replans%s%s\n", problem.c_str(), target, k,
                     ds.fraction, dir.x(), dir.y(), dir.z(), r.passed ? "passed" : "FAILED", r.replans.size(),
                     r.replans.empty() ? "" : " — ", r.replans.empty() ? "" : (r.replans.back().success ? "ok" : r.replans.back().failure.c_str()));
        for (const auto& why : r.reasons) std::fprintf(stderr, "    - %s\n", why.c_str());
      }
      std::sort(secs.begin(), secs.end());
      const double med = secs.empty() ? 0 : secs.size() % 2 ? secs[secs.size() / 2]
                                                              : 0.5 * (secs[secs.size() / 2 - 1] + secs[secs.size() / 2]);
      std::printf("| %s | %s 1 cm | %d | %d | %d | %d / %d | %.2f | %.2f |\n", problem.c_str(), target, n, replanned, passed,
                  ok, attempts, med, secs.empty() ? 0.0 : secs.back());
      std::fflush(stdout);
    }
    fs::remove_all(out);
  }
}
