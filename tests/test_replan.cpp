// Replanning after a disturbance (docs/robustness.md): `tangle solve --execute --disturb ...`
// pushes the ring in the hand (a slip) or moves the card mid-run; the executor notices, replans
// from the current state (planner/manipulation/replan.cpp) and must still end at the goal in
// physics. The measurement over many seeded disturbances is bench/bench_replan.cpp.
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
#include "exec/executor.hpp"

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

RunOutcome solveAndExecute(const std::string& problem, const std::string& disturb, const fs::path& out,
                           const std::string& grasp = "friction") {
  const std::string cmd = std::string(TANGLE_BINARY) + " solve " + src("scenarios/" + problem + ".yaml") +
                          " --seed 1 --out " + out.string() + " --execute --grasp " + grasp + " " + disturb + " > " + out.string() +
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
  ASSERT_EQ(r.exec["disturbances"].size(), 1u) << what;
  EXPECT_GT(r.exec["disturbances"][0]["applied_m"].get<double>(), 0.005) << what << ": the push hardly moved anything";
}

struct Case {
  std::string problem, disturb, grasp = "friction";
};

class RingSlip : public ::testing::TestWithParam<Case> {};

// The slip is imposed on one hold and kept apart from the slip physics causes: the ring turned
// in the tool frame by what was applied (slip / R about its axis), and held since.
void expectImposedInOneHold(const RunOutcome& r, const std::string& what) {
  ASSERT_TRUE(r.exec.is_object()) << what;
  const double applied = r.exec["disturbances"][0]["applied_m"].get<double>();
  int imposed = 0;
  for (const json& h : r.exec["holds"]) {
    EXPECT_LT(h["max_slip_m"].get<double>(), 0.002) << what << ": " << h.dump();
    EXPECT_LT(h["max_slip_rad"].get<double>(), 0.02) << what << ": " << h.dump();
    if (h["imposed_slip_rad"].get<double>() == 0) continue;
    ++imposed;
    EXPECT_NEAR(h["imposed_slip_rad"].get<double>(), applied / 0.08, 0.01) << what << ": " << h.dump();
    EXPECT_LT(h["imposed_slip_m"].get<double>(), 0.002) << what << ": the turn is about the ring's own axis";
  }
  EXPECT_EQ(imposed, 1) << what;
}

}  // namespace

// A 1 cm slip of the ring through the hand mid-run: the grip stays shut, the ring is off the
// plan's grasp in the tool frame, replanned, still at the goal. (Times and senses where the card
// does not block the slip: ChangeHole's ring, threaded through a hole at 40 %, cannot turn that
// way.) Friction grasps on all four problems; weld grasps (the weld made again where the slip
// put the ring) on two.
TEST_P(RingSlip, RecoversAndReachesTheGoal) {
  const Case c = GetParam();
  const fs::path out = tmpDir(c.problem + "_" + c.grasp);
  const RunOutcome r = solveAndExecute(c.problem, "--disturb " + c.disturb, out, c.grasp);
  const std::string what = c.problem + " " + c.grasp + " " + c.disturb;
  expectRecovered(r, what);
  expectImposedInOneHold(r, what);
  if (!HasFailure()) {
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}

INSTANTIATE_TEST_SUITE_P(AllProblems, RingSlip,
                         ::testing::Values(Case{"takeout", "frac=0.4,target=ring,slip=0.01"},
                                           Case{"flipreinsert", "frac=0.4,target=ring,slip=0.01"},
                                           Case{"changehole", "frac=0.6,target=ring,slip=-0.01"},
                                           Case{"centerhook", "frac=0.4,target=ring,slip=0.01"},
                                           Case{"takeout", "frac=0.4,target=ring,slip=0.01", "weld"},
                                           Case{"changehole", "frac=0.6,target=ring,slip=-0.01", "weld"}),
                         [](const auto& info) { return info.param.problem + "_" + info.param.grasp; });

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
  const auto d = tangle::exec::parseDisturbance("t=4.5,target=ring,dx=0.01,dz=-0.002");
  EXPECT_DOUBLE_EQ(d.t, 4.5);
  EXPECT_EQ(d.target, tangle::exec::DisturbanceSpec::Target::Ring);
  EXPECT_DOUBLE_EQ(d.offset.x(), 0.01);
  EXPECT_DOUBLE_EQ(d.offset.y(), 0.0);
  EXPECT_DOUBLE_EQ(d.offset.z(), -0.002);
  const auto f = tangle::exec::parseDisturbance("frac=0.4,target=card,dy=0.01");
  EXPECT_LT(f.t, 0);
  EXPECT_DOUBLE_EQ(f.fraction, 0.4);
  EXPECT_EQ(f.target, tangle::exec::DisturbanceSpec::Target::Card);
  const auto s = tangle::exec::parseDisturbance("frac=0.5,target=ring,slip=-0.01");
  EXPECT_TRUE(s.bySlip);
  EXPECT_DOUBLE_EQ(s.slip, -0.01);
  for (const char* bad : {"", "t=1", "target=ring", "t=x,target=ring", "t=1,target=cup", "t=1,target=ring,dw=1",
                          "t=-1,target=ring", "frac=2,target=ring", "t=1,target=ring,dx=0.5", "t=1,,target=ring",
                          "t=1,target=card,slip=0.01", "t=1,target=ring,slip=0.01,dx=0.01", "t=1,target=ring,slip=1"})
    EXPECT_THROW(tangle::exec::parseDisturbance(bad), tangle::InputError) << bad;
}

TEST(Disturbance, BadSpecIsExitCode2) {
  const fs::path out = tmpDir("bad");
  const std::string cmd = std::string(TANGLE_BINARY) + " solve " + src("scenarios/takeout.yaml") + " --out " +
                          out.string() + " --execute --disturb t=1,target=moon > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 2);
  fs::remove_all(out);
}

// A push is physical: the TakeOut ring, threaded through a hole and on its fixture, is pushed
// 5 cm along each world axis before the first grasp. The card must stop it in some directions,
// and in none may the ring end up inside the card.
TEST(Disturbance, PushStopsAtContact) {
  const auto s = tangle::planner::loadScenario(src("scenarios/takeout.yaml"));
  const fs::path out = tmpDir("push");
  fs::create_directories(out);
  tangle::planner::SolveOptions o;
  o.seed = 1;
  o.savedSceneXml = (out / "scene.xml").string();
  const auto solved = tangle::planner::solveTwoLevel(s, o);
  ASSERT_TRUE(solved.success()) << solved.report.failure;
  tangle::plan::Plan plan = solved.plan;
  // Only the approach: up to the first grasp, with the ring still on its fixture.
  ASSERT_FALSE(plan.events.empty());
  const double tGrasp = plan.events.front().t;
  while (plan.samples.size() > 2 && plan.samples.back().t >= tGrasp - 0.2) plan.samples.pop_back();
  plan.events.clear();
  plan.graspSwitches = 0;  // no events left, so no hand-offs
  plan.goalRing = plan.samples.back().ring;
  ASSERT_GT(plan.duration(), 0.3);
  int stopped = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      tangle::exec::DisturbanceSpec ds;
      ds.t = 0.1;
      ds.target = tangle::exec::DisturbanceSpec::Target::Ring;
      ds.offset[axis] = 0.05 * sign;
      tangle::exec::ExecOptions eo;
      eo.disturbances = {ds};
      const auto r = tangle::exec::execute(plan, o.savedSceneXml, eo, nullptr);
      const std::string what = "axis " + std::to_string(axis) + " sign " + std::to_string(sign);
      ASSERT_EQ(r.disturbancesApplied.size(), 1u) << what;
      const auto& a = r.disturbancesApplied[0];
      EXPECT_EQ(a.kind, "push") << what;
      EXPECT_NEAR(a.asked, 0.05, 1e-12) << what;
      EXPECT_LE(a.applied, a.asked + 1e-12) << what;
      stopped += a.applied < a.asked;
      std::printf("%s: %s\n", what.c_str(), a.text.c_str());
      if (a.applied < a.asked) {
        EXPECT_FALSE(a.stoppedBy.empty()) << what;
      }
      for (const auto& [pair, depth] : r.penetrationByCategory)
        if (pair.find("card") != std::string::npos && pair.find("ring") != std::string::npos) {
          EXPECT_LT(depth, 0.001) << what << ": " << a.text;
        }
      // The fixture holds the ring where the push left it.
      const double moved = (r.finalRing.p - plan.goalRing.p).norm();
      EXPECT_NEAR(moved, a.applied, 0.003) << what << ": " << a.text;
    }
  }
  EXPECT_GE(stopped, 2) << "a threaded ring went 5 cm along almost every axis";
  fs::remove_all(out);
}
