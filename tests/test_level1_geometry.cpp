// Level 1's view of the card from the geometry alone: material, voids, the ring's gap, chord
// poses (lift / projection / validity against MuJoCo), hook sites and the seeded hooked-pose
// sampler.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "planner/object/hook_sampler.hpp"
#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

std::shared_ptr<RingWorld> shippedWorld() {
  const std::string model = sim::sourcePath("models/puzzle/ring_card.xml");
  return std::make_shared<RingWorld>(sim::loadModel(model), model);
}

}  // namespace

TEST(CardLayout, ReadsTheShippedCard) {
  auto world = shippedWorld();
  const CardLayout layout(*world);
  EXPECT_EQ(layout.material().size(), 5u);
  EXPECT_NEAR(layout.halfThickness(), 0.0025, 1e-9);
  ASSERT_EQ(layout.voidCount(), 3);  // outside, hole_a, hole_b
  EXPECT_EQ(layout.voidInfo(0).name, "outside");
  std::set<std::string> holes{layout.voidInfo(1).name, layout.voidInfo(2).name};
  EXPECT_EQ(holes, (std::set<std::string>{"hole_a", "hole_b"}));
  EXPECT_EQ(layout.voidInfo(layout.voidAt({-0.08, 0})).name, "hole_a");
  EXPECT_EQ(layout.voidInfo(layout.voidAt({0.08, 0.01})).name, "hole_b");
  EXPECT_EQ(layout.voidAt({0, 0}), -1);      // the bridge
  EXPECT_EQ(layout.voidAt({0, 0.2}), 0);     // above the card
  EXPECT_EQ(layout.voidAt({-0.3, -0.1}), 0);  // left of it
  const auto& a = layout.voidInfo(layout.voidAt({-0.08, 0}));
  EXPECT_NEAR(a.lo.x(), -0.105, 1e-3);
  EXPECT_NEAR(a.hi.y(), 0.025, 1e-3);
  // The ring: 80 mm radius, 6 mm tube, the gap centred on +x with 7 mm free between the caps.
  EXPECT_NEAR(layout.ring().centreRadius, 0.08, 1e-9);
  EXPECT_NEAR(layout.ring().tubeRadius, 0.006, 1e-9);
  EXPECT_NEAR(layout.ring().gapCentreAngle, 0, 1e-9);
  EXPECT_NEAR(layout.ring().freeGap(), 0.007, 1e-6);
}

// A chord pose lifted to 3-D has its crossings where the plane says, the linking numbers its
// sign says, and projecting it back gives it again.
TEST(ChordPose, LiftProjectAndLinking) {
  auto world = shippedWorld();
  const CardLayout layout(*world);
  const RingShape& ring = layout.ring();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    ChordPose c;
    c.centre = Eigen::Vector2d(0.1 * u(rng), 0.1 * u(rng));
    c.theta = M_PI * u(rng);
    c.spin = M_PI * u(rng);
    c.sign = u(rng) > 0 ? 1 : -1;
    const sim::Pose p = liftChord(c, ring);
    const auto back = projectToChord(p, ring);
    ASSERT_TRUE(back);
    // The projection may name the crossings the other way round (theta + pi, other sign).
    const bool same = std::abs(std::remainder(back->theta - c.theta, 2 * M_PI)) < 1e-6;
    EXPECT_LT((back->centre - c.centre).norm(), 1e-9);
    EXPECT_EQ(back->sign, same ? c.sign : -c.sign);
    const sim::Pose again = liftChord(*back, ring);
    EXPECT_LT(sim::angleBetween(again.q, p.q), 1e-6) << i;
  }
  // Hooked through hole_a (P1) with P2 above the card: linking +sign with hole_a.
  ChordPose hooked;
  hooked.centre = Eigen::Vector2d(-0.08, 0.08);
  hooked.theta = -M_PI / 2;
  hooked.spin = M_PI / 2;
  for (int sign : {1, -1}) {
    hooked.sign = sign;
    const sim::Pose p = liftChord(hooked, ring);
    EXPECT_TRUE(world->isValid(p));
    EXPECT_EQ(world->linking(p), (std::array<int, 2>{sign, 0}));
    EXPECT_TRUE(chordValid(layout, hooked.centre, hooked.theta, ChordMode::Hooked));
  }
  // The gap at P1 with P1 inside the rim above hole_a: valid in MuJoCo too (the card sits in
  // the gap), but not with the gap elsewhere.
  ChordPose door = hooked;
  door.centre.y() += 0.0375 - 0.0;  // P1 at y = 0.0375, the middle of the rim
  door.spin = 0;
  EXPECT_TRUE(chordValid(layout, door.centre, door.theta, ChordMode::GapAtP1));
  EXPECT_FALSE(chordValid(layout, door.centre, door.theta, ChordMode::Hooked));
  EXPECT_TRUE(world->isValid(liftChord(door, ring)));
  door.spin = 0.2;
  EXPECT_FALSE(world->isValid(liftChord(door, ring)));
}

// Whatever the plane test accepts, MuJoCo accepts: random chord poses near the card.
TEST(ChordPose, PlaneValidityIsConservative) {
  auto world = shippedWorld();
  const CardLayout layout(*world);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-0.26, 0.26), uy(-0.2, 0.2), ua(-M_PI, M_PI);
  int tested = 0, agreed = 0;
  for (int i = 0; i < 20000 && tested < 1500; ++i) {
    ChordPose c;
    c.centre = Eigen::Vector2d(ux(rng), uy(rng));
    c.theta = ua(rng);
    const int mode = i % 3;
    c.spin = mode == 0 ? 0 : mode == 1 ? M_PI : ua(rng);
    if (mode == 2 && std::abs(std::remainder(c.spin, M_PI)) < 1e-3) continue;
    c.sign = i % 2 ? 1 : -1;
    if (!chordValid(layout, c.centre, c.theta, chordModeOfSpin(c.spin))) continue;
    ++tested;
    const bool ok = world->isValid(liftChord(c, layout.ring()));
    agreed += ok;
    if (!ok)
      ADD_FAILURE() << "chord pose valid in the plane, not in MuJoCo: "
                    << world->describe(world->check(liftChord(c, layout.ring())));
  }
  EXPECT_GT(tested, 1000);
  EXPECT_EQ(agreed, tested);
}

TEST(HookSampler, FindsTheFiveSitesOfTheShippedCard) {
  HookSampler sampler(shippedWorld());
  std::set<std::string> names;
  for (const HookSite& s : sampler.sites()) names.insert(s.name);
  EXPECT_EQ(names, (std::set<std::string>{"hole_a/top", "hole_a/left", "hole_b/top", "hole_b/right", "hole_a+hole_b"}));
  const HookSite* bridge = sampler.find("hole_a+hole_b");
  ASSERT_NE(bridge, nullptr);
  EXPECT_EQ(bridge->linking(1), (std::array<int, 2>{1, -1}));
  EXPECT_EQ(sampler.find("hole_a/top")->linking(-1), (std::array<int, 2>{-1, 0}));
  EXPECT_EQ(sampler.find("hole_b/right")->linking(1), (std::array<int, 2>{0, 1}));
}

TEST(HookSampler, SamplesValidHookedPosesAtEverySiteAndSign) {
  auto world = shippedWorld();
  HookSampler sampler(world);
  std::mt19937_64 rng(11);
  for (const HookSite& site : sampler.sites())
    for (int sign : {1, -1})
      for (int k = 0; k < 5; ++k) {
        const auto p = sampler.sample(site, sign, rng);
        ASSERT_TRUE(p) << site.name << " sign " << sign;
        EXPECT_TRUE(world->isValid(*p));
        EXPECT_EQ(world->linking(*p), site.linking(sign)) << site.name;
      }
  // Same seed, same poses.
  std::mt19937_64 a(5), b(5);
  const auto pa = sampler.sample(sampler.sites().front(), 1, a), pb = sampler.sample(sampler.sites().front(), 1, b);
  ASSERT_TRUE(pa && pb);
  EXPECT_EQ(pa->toArray7(), pb->toArray7());
}

TEST(HookSampler, InstancesHaveTheirProblemsTopology) {
  auto world = shippedWorld();
  HookSampler sampler(world);
  std::mt19937_64 rng(2);
  for (Problem p : {Problem::TakeOut, Problem::ChangeHole, Problem::FlipReinsert, Problem::CenterHook})
    for (int k = 0; k < 4; ++k) {
      const auto inst = sampler.instance(p, rng);
      ASSERT_TRUE(inst) << problemName(p);
      std::string why;
      EXPECT_TRUE(topologyMatches(p, world->linking(inst->start), world->linking(inst->goal), &why))
          << problemName(p) << ": " << why;
      EXPECT_TRUE(world->isValid(inst->start));
      EXPECT_TRUE(world->isValid(inst->goal));
    }
}
