// OMPL baselines (planner/object/baselines.hpp): a free-space query solves and its path passes
// checkRingMotion; bad names throw; the time limit holds on a narrow-passage query.
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "planner/object/baselines.hpp"
#include "planner/object/ring_problem.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

Scenario takeout() { return loadScenario(sim::sourcePath("scenarios/takeout.yaml")); }

}  // namespace

TEST(Baselines, RRTConnectSolvesAFreeSpaceQuery) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Scenario s = takeout();
  auto world = makeRingWorld(s);
  // Both well in front of the card (robot side), not on one straight line of free motion.
  const sim::Pose a = parsePoseSpec("-0.2,0.05,-0.2:x-90", "test", "a");
  const sim::Pose b = parsePoseSpec("0.2,-0.1,-0.25:y90z30", "test", "b");
  ASSERT_TRUE(world->isValid(a));
  ASSERT_TRUE(world->isValid(b));
  BaselineOptions o;
  o.planner = "RRTConnect";
  o.timeLimit = 5;
  o.seed = 7;
  const BaselineRun r = runBaseline(world, a, b, o);
  ASSERT_TRUE(r.solved) << r.status;
  EXPECT_TRUE(r.exact && r.verified && !r.overran);
  EXPECT_LT(r.seconds, 5.0);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_LT(ringTravel(r.path.front(), a, world->ringRadius()), 1e-9);
  EXPECT_LT(ringTravel(r.path.back(), b, world->ringRadius()), 1e-9);
  for (size_t i = 0; i + 1 < r.path.size(); ++i)
    EXPECT_TRUE(checkRingMotion(*world, r.path[i], r.path[i + 1], o.params.resolution)) << "edge " << i;
}

TEST(Baselines, UnknownNamesThrow) {
  const Scenario s = takeout();
  auto world = makeRingWorld(s);
  BaselineOptions o;
  o.planner = "RRTStarStar";
  EXPECT_THROW(runBaseline(world, s.ringStart, s.ringGoal, o), std::invalid_argument);
  o.planner = "PRM";
  o.sampler = "gaussian-ish";
  EXPECT_THROW(runBaseline(world, s.ringStart, s.ringGoal, o), std::invalid_argument);
}

static double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TEST(Baselines, TimeLimitIsHonouredOnTheHookedQuery) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Scenario s = takeout();
  auto world = makeRingWorld(s);
  for (const char* planner : {"RRTConnect", "LazyPRM"}) {
    BaselineOptions o;
    o.planner = planner;
    o.timeLimit = 1.0;
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuSeconds();
    const BaselineRun r = runBaseline(world, s.ringStart, s.ringGoal, o);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Time the process did not run (wall - CPU) is the machine's load, given back, never more:
    // a planner that overran while it ran still fails.
    const double starved = std::max(0.0, took - (processCpuSeconds() - cpu0));
    EXPECT_LT(took, 1.5 + starved) << planner << ": wall " << took << " s, starved " << starved << " s";
    EXPECT_LT(r.seconds, 1.5 + starved) << planner;
    EXPECT_FALSE(r.overran) << planner << " " << r.seconds;
    if (r.solved) {
      EXPECT_TRUE(r.verified);
    }
  }
}

TEST(Baselines, SummaryMedians) {
  const RunSummary m = summarize({3, 1, 2, 30}, {true, true, false, false});
  EXPECT_EQ(m.runs, 4);
  EXPECT_EQ(m.successes, 2);
  EXPECT_DOUBLE_EQ(m.successRate, 0.5);
  EXPECT_DOUBLE_EQ(m.medianSuccessSeconds, 2);
  EXPECT_DOUBLE_EQ(m.medianSeconds, 2.5);
  EXPECT_EQ(summarize({5}, {false}).medianSuccessSeconds, -1);
}
