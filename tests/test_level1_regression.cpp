// Level 1's success-rate gate (ctest -L regression): a fixed seeded set of random valid instances
// of every problem type (HookSampler: every hook site, both signs, random spin, tilt and offset;
// TakeOut goals free in front of the card) through the shipped roadmap, and through a roadmap
// built by `auto` on each variant geometry. Every path is re-checked by the test-side checker;
// the rate must be >= 99 % per family, each query within its 30 s limit.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "planner/object/auto_roadmap.hpp"
#include "planner/object/hook_sampler.hpp"
#include "sim/error.hpp"
#include "tests/ring_path_check.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

constexpr double kLimit = 30;

void sweep(const std::string& model, const std::shared_ptr<Roadmap>& roadmap, int perFamily, std::uint64_t seed) {
  auto world = std::make_shared<RingWorld>(sim::loadModel(model), model);
  const HookSampler sampler(world);
  for (Problem p : {Problem::TakeOut, Problem::ChangeHole, Problem::FlipReinsert, Problem::CenterHook}) {
    std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(p));
    int solved = 0, grown = 0;
    double worst = 0;
    for (int i = 0; i < perFamily; ++i) {
      const auto inst = sampler.instance(p, rng);
      ASSERT_TRUE(inst) << problemName(p);
      RingPlanner planner(world, roadmap, {}, seed + static_cast<std::uint64_t>(i));
      const auto r = planner.query(inst->start, inst->goal, ompl::base::timedPlannerTerminationCondition(kLimit));
      worst = std::max(worst, r.seconds);
      EXPECT_LT(r.seconds, kLimit * 1.1);
      if (!r.solved) {
        std::printf("  %s #%d %s -> %s: %s\n", problemName(p).c_str(), i, inst->startSite.c_str(),
                    inst->goalSite.c_str(), r.failure.c_str());
        continue;
      }
      grown += r.grownVertices > 0;
      const int failures = ::testing::Test::HasFailure();
      ringcheck::expectPathValid(*world, p, inst->start, inst->goal, r.path, problemName(p) + " #" + std::to_string(i));
      solved += ::testing::Test::HasFailure() == failures;
    }
    std::printf("%s %s: %d/%d solved and re-checked (%d with query-time growth), slowest %.3f s\n", model.c_str(),
                problemName(p).c_str(), solved, perFamily, grown, worst);
    EXPECT_GE(solved, 0.99 * perFamily) << problemName(p);
  }
}

}  // namespace

TEST(Level1SuccessRate, ShippedGeometryAndRoadmap) {
  auto roadmap = std::make_shared<Roadmap>(Roadmap::load(sim::sourcePath("scenarios/roadmaps/ring_card.yaml")));
  sweep(sim::sourcePath("models/puzzle/ring_card.xml"), roadmap, 100, 1);
}

class Level1SuccessRateOnVariant : public ::testing::TestWithParam<std::string> {};

TEST_P(Level1SuccessRateOnVariant, AutoRoadmap) {
  const std::string model = sim::sourcePath("models/puzzle/variants/" + GetParam() + "/ring_card.xml");
  auto world = std::make_shared<RingWorld>(sim::loadModel(model), model);
  auto roadmap = std::make_shared<Roadmap>();
  const auto rep = buildAutoRoadmap(world, {}, {}, ompl::base::plannerNonTerminatingCondition(), *roadmap);
  ASSERT_TRUE(rep.connected) << rep.message;
  sweep(model, roadmap, 50, 2);
}

INSTANTIATE_TEST_SUITE_P(Variants, Level1SuccessRateOnVariant, ::testing::Values("wide_holes", "small_ring"));
