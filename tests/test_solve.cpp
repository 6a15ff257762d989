// Level 2 end to end: `tangle solve` on all four problems, every plan replayed and re-checked by
// the test-side validator (tests/plan_validator.hpp), which shares no code with the planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/plan_validator.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;

namespace {

using testutil::topologyOf;

std::string src(const std::string& rel) { return std::string(TANGLE_SOURCE_DIR) + "/" + rel; }

int solve(const std::string& problem, int seed, const fs::path& out, const std::string& extra = "") {
  const std::string cmd = std::string(TANGLE_BINARY) + " solve " + src("scenarios/" + problem + ".yaml") +
                          " --seed " + std::to_string(seed) + " --out " + out.string() + " " + extra + " > " +
                          (out.string() + ".log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path tmpDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tangle_solve_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

class SolveProblem : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(SolveProblem, TenSeedsGiveValidPlans) {
  const std::string p = GetParam();
  int solved = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const fs::path out = tmpDir(p + std::to_string(seed));
    const int rc = solve(p, seed, out);
    std::ifstream log(out.string() + ".log");
    const std::string text((std::istreambuf_iterator<char>(log)), {});
    ASSERT_EQ(rc, 0) << p << " seed " << seed << ":\n" << text;
    const auto r = plancheck::validate(out.string(), [&](int a0, int b0, int a1, int b1) { return topologyOf(p, a0, b0, a1, b1); });
    EXPECT_TRUE(r.ok) << p << " seed " << seed << ": " << r.samples << " samples, worst penetration "
                      << r.worstPenetration * 1e3 << " mm\n" << r.summary();
    solved += r.ok;
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
  EXPECT_EQ(solved, 10);
}

INSTANTIATE_TEST_SUITE_P(AllProblems, SolveProblem,
                         ::testing::Values("takeout", "flipreinsert", "changehole", "centerhook"));

TEST(SolveValidator, CatchesATeleportedRing) {
  const fs::path out = tmpDir("teleport");
  ASSERT_EQ(solve("takeout", 1, out), 0);
  auto ok = [](int a0, int b0, int a1, int b1) { return topologyOf("takeout", a0, b0, a1, b1); };
  const auto base = plancheck::validate(out.string(), ok);
  ASSERT_TRUE(base.ok) << base.summary();
  nlohmann::json plan = nlohmann::json::parse(std::ifstream(out / "plan.json"));
  auto& s = plan["samples"][plan["samples"].size() / 2];
  s["ring"][2] = s["ring"][2].get<double>() + 0.05;  // 5 cm up, out of the gripper
  std::ofstream(out / "plan.json") << plan.dump();
  const auto r = plancheck::validate(out.string(), ok);
  EXPECT_FALSE(r.ok);
  fs::remove_all(out);
}

TEST(Solve, SameSeedGivesIdenticalPlan) {
  const fs::path a = tmpDir("detA"), b = tmpDir("detB");
  ASSERT_EQ(solve("flipreinsert", 7, a), 0);
  ASSERT_EQ(solve("flipreinsert", 7, b), 0);
  std::ifstream fa(a / "plan.json"), fb(b / "plan.json");
  const std::string ta((std::istreambuf_iterator<char>(fa)), {}), tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_FALSE(ta.empty());
  EXPECT_TRUE(ta == tb) << "plan.json differs between two runs with seed 7";
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Solve, ReportSaysWhichPhaseFailed) {
  const fs::path out = tmpDir("fail");
  // Far too little time: the solve must stop, exit 1 and say the time limit ended it.
  const int rc = solve("centerhook", 1, out, "--time-limit 0.05");
  EXPECT_EQ(rc, 1);
  nlohmann::json rep = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_FALSE(rep["success"].get<bool>());
  EXPECT_EQ(rep["failed_phase"], "time_limit") << rep.dump();
  EXPECT_LT(rep["time"]["total"].get<double>(), 0.05 * 1.1 + 0.5);
  fs::remove_all(out);
}

TEST(Solve, TimeLimitStopsLevelTwo) {
  // The limit is cut from this machine's own solve, so a faster machine cannot finish inside it:
  // the model set-up (which cannot be interrupted) plus a sixth of the planning that follows (a
  // margin for the load changing between the two runs).
  const fs::path full = tmpDir("limit_full");
  ASSERT_EQ(solve("centerhook", 1, full), 0) << full;
  const nlohmann::json whole = nlohmann::json::parse(std::ifstream(full / "report.json"));
  const double setup0 = whole["time"]["setup"].get<double>(), total0 = whole["time"]["total"].get<double>();
  const double limit = setup0 + (total0 - setup0) / 6;
  fs::remove_all(full);

  const fs::path out = tmpDir("limit");
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = solve("centerhook", 1, out, "--time-limit " + std::to_string(limit));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(rc, 1) << "a full solve took " << total0 << " s, limit " << limit << " s";
  nlohmann::json rep = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_FALSE(rep["success"].get<bool>());
  EXPECT_EQ(rep["failed_phase"], "time_limit") << rep.dump();
  // Past the limit (or the set-up, if a loaded machine made it outlast the limit), T + 10 % plus a
  // margin for the process's start-up and writing.
  const double setup = rep["time"]["setup"].get<double>();
  const double bound = std::max(limit, setup) * 1.1 + 0.5;
  EXPECT_LT(rep["time"]["total"].get<double>(), bound) << rep.dump();
  EXPECT_LT(wall, bound + 3.0);
  if (setup + rep["time"]["ring_planning"].get<double>() < limit) {
    // Level 2 had time to start, so the limit stopped it there.
    EXPECT_GT(rep["time"]["grasp_search"].get<double>() + rep["time"]["arm_planning"].get<double>(), 0.0)
        << rep.dump();
  }
  fs::remove_all(out);
}

// The plan is a function of the seed alone: one thread instead of two (the retreat planned
// after the approach instead of beside it, every candidate on one thread), or two threads on
// one core (other interleavings), must give the same plan.json byte for byte.
TEST(Solve, PlanDoesNotDependOnThreadsOrTiming) {
  const fs::path two = tmpDir("thr2"), one = tmpDir("thr1"), core = tmpDir("core1");
  ASSERT_EQ(solve("centerhook", 2, two), 0);
  ASSERT_EQ(solve("centerhook", 2, one, "--threads 1"), 0);
  auto text = [](const fs::path& d) {
    std::ifstream f(d / "plan.json");
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  const std::string a = text(two);
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == text(one)) << "plan.json differs between --threads 2 and --threads 1 (CenterHook seed 2)";
  if (std::system("command -v taskset > /dev/null 2>&1") == 0) {
    const std::string cmd = "taskset -c 0 " + std::string(TANGLE_BINARY) + " solve " + src("scenarios/centerhook.yaml") +
                            " --seed 2 --out " + core.string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_TRUE(a == text(core)) << "plan.json differs when both threads share one core (CenterHook seed 2)";
  }
  nlohmann::json rep = nlohmann::json::parse(std::ifstream(two / "report.json"));
  EXPECT_GT(rep["time"]["recheck"].get<double>(), 0.0) << rep.dump();
  for (const auto& d : {two, one, core}) {
    fs::remove_all(d);
    fs::remove(d.string() + ".log");
  }
}
