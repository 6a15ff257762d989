// planner/manipulation/track.hpp's simplifyMotions: at the deadline the track is left as it was
// and the solve must fail, instead of a plan with some motions simplified and others not (which
// motions would depend on the machine's speed, not on the seed).
#include <gtest/gtest.h>

#include <ompl/base/PlannerTerminationCondition.h>

#include "planner/manipulation/solve_context.hpp"
#include "planner/manipulation/track.hpp"

using namespace tangle;

namespace {

std::string src(const std::string& rel) { return std::string(TANGLE_SOURCE_DIR) + "/" + rel; }

// A track of one free motion of the right arm: side pose -> a detour -> side pose.
planner::Track detour(const planner::ManipWorld& w) {
  const planner::ArmQ side = w.robot().keyArm("side", plan::Arm::Right);
  planner::ArmQ out = side;
  out[0] -= 0.3;
  out[3] += 0.2;
  std::vector<double> base = w.homeQpos();
  w.robot().setArm(base, plan::Arm::Right, side);
  planner::Track t;
  for (const auto& q : {side, out, side}) {
    std::vector<double> st = base;
    w.robot().setArm(st, plan::Arm::Right, q);
    t.frames.push_back({st, plan::Holder::None, plan::Phase::Rest});
  }
  t.motions.push_back({0, 3, plan::Arm::Right, {side, out, side}, base, plan::Holder::None, plan::Phase::Rest, 7});
  return t;
}

}  // namespace

TEST(SimplifyMotions, AtTheDeadlineTheTrackIsLeftAsItWas) {
  planner::SolveContext ctx(planner::loadScenario(src("scenarios/takeout.yaml")));
  const auto w = ctx.manipWorld(nullptr);
  for (int workers : {1, 2}) {
    planner::Track t = detour(*w);
    double seconds = -1;
    EXPECT_FALSE(simplifyMotions(t, *w, ompl::base::PlannerTerminationCondition([] { return true; }), workers, seconds));
    EXPECT_EQ(t.frames.size(), 3u);
    EXPECT_EQ(t.motions.size(), 1u);
    EXPECT_GE(seconds, 0);
  }
  // With time left the detour is cut (side -> side directly) and spliced in.
  planner::Track t = detour(*w);
  double seconds = -1;
  EXPECT_TRUE(simplifyMotions(t, *w, ompl::base::PlannerTerminationCondition([] { return false; }), 2, seconds));
  EXPECT_TRUE(t.motions.empty());
  EXPECT_EQ(t.frames.size(), 2u);  // the two ends
  for (const auto& f : t.frames)
    EXPECT_NEAR(w->robot().getArm(f.state, plan::Arm::Right)[0], w->robot().keyArm("side", plan::Arm::Right)[0], 1e-12);
}
