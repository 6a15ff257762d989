// The card, the ring and their narrow passage, checked on the object-only model.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <thread>

#include "sim/collision.hpp"
#include "sim/error.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

using namespace tangle::sim;

namespace {

class PuzzleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model = loadModel(sourcePath("models/puzzle/ring_card.xml"));
    puzzle = Puzzle::find(model.get(), "ring_card.xml");
    card = puzzle.cardPose(model.get());
    qpos.assign(model->qpos0, model->qpos0 + model->nq);
  }
  // Ring pose given in the card frame (x along the width, y up, z the card normal).
  std::vector<double> withRing(const Pose& inCard) {
    std::vector<double> q = qpos;
    puzzle.setRingPose(q, card * inCard);
    return q;
  }
  std::array<int, 2> links(const Pose& inCard) { return puzzle.linking(model.get(), card * inCard); }

  ModelPtr model;
  Puzzle puzzle;
  Pose card;
  std::vector<double> qpos;
};

// Ring plane = card y-z plane, centred so the centre line crosses the card plane at
// (x, yCross) and (x, yCross + 2R); `spin` turns the ring about its own axis (card x), moving the
// gap (at ring +x, i.e. card +z when spin = 0) along the circle.
Pose hookedPose(double x, double yCross, double R, double spin) {
  // Half a turn about (x + z): ring z -> card x, ring x -> card z.
  const Eigen::Quaterniond base = axisAngle(Eigen::Vector3d(1, 0, 1), M_PI);
  Pose p;
  p.p = Eigen::Vector3d(x, yCross + R, 0);
  p.q = axisAngle(Eigen::Vector3d::UnitX(), spin) * base;
  return p;
}

}  // namespace

TEST_F(PuzzleTest, PartsExistWithFreeRing) {
  EXPECT_GE(puzzle.ring.segments, 16);
  EXPECT_EQ(model->jnt_type[puzzle.ringJoint], mjJNT_FREE);
  EXPECT_NEAR(model->site_size[3 * puzzle.holeSite[0]], 0.025, 1e-12);
  // Hole site: the smallest half-size is the card normal (the site's z).
  for (int s : puzzle.holeSite) {
    EXPECT_LT(model->site_size[3 * s + 2], model->site_size[3 * s]);
    EXPECT_LT(model->site_size[3 * s + 2], model->site_size[3 * s + 1]);
  }
}

TEST_F(PuzzleTest, HookedPoseFrameIsWhatTheTestsAssume) {
  // The ring's z axis must be the card x axis, and ring +x (the gap) the card +z at spin 0.
  const Pose p = hookedPose(-0.08, 0, 0.08, 0);
  EXPECT_LT((p.q * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((p.q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST_F(PuzzleTest, GapIsANarrowPassage) {
  // Free play of the card in the gap: chord between cap centres minus both caps minus the card.
  const double R = puzzle.ring.centreRadius, r = puzzle.ring.tubeRadius;
  // The gap spans the angle not covered by capsules: find the two capsule ends nearest +x.
  double gapHalf = M_PI;
  for (int g = 0; g < model->ngeom; ++g) {
    if (model->geom_bodyid[g] != puzzle.ringBody) continue;
    const Pose l = Pose::fromMujoco(model->geom_pos + 3 * g, model->geom_quat + 4 * g);
    for (double s : {-1.0, 1.0}) {
      const Eigen::Vector3d e = l.p + s * (l.q * Eigen::Vector3d(0, 0, model->geom_size[3 * g + 1]));
      gapHalf = std::min(gapHalf, std::abs(std::atan2(e.y(), e.x())));
    }
  }
  const double freeGap = 2 * R * std::sin(gapHalf) - 2 * r;
  const double cardThickness = 2 * 0.0025;
  EXPECT_GT(freeGap, cardThickness);
  EXPECT_LE(freeGap - cardThickness, 0.003);  // the bound on total clearance
}

TEST_F(PuzzleTest, HookedThroughHoleAIsFreeAndLinked) {
  const Pose hooked = hookedPose(-0.08, 0, puzzle.ring.centreRadius, 0);
  CollisionChecker checker(model.get());
  const CheckResult r = checker.check(withRing(hooked));
  EXPECT_TRUE(r.valid) << checker.describe(r);
  const auto l = links(hooked);
  EXPECT_EQ(std::abs(l[0]), 1);
  EXPECT_EQ(l[1], 0);
  // Flipped (turned half a turn about the card's vertical): the opposite sign.
  Pose flipped = hooked;
  flipped.q = axisAngle(Eigen::Vector3d::UnitY(), M_PI) * hooked.q;
  EXPECT_TRUE(checker.isValid(withRing(flipped)));
  EXPECT_EQ(links(flipped)[0], -l[0]);
}

TEST_F(PuzzleTest, HookedThroughHoleBIsLinkedWithBOnly) {
  const Pose hooked = hookedPose(0.08, 0, puzzle.ring.centreRadius, 0);
  CollisionChecker checker(model.get());
  EXPECT_TRUE(checker.isValid(withRing(hooked)));
  const auto l = links(hooked);
  EXPECT_EQ(l[0], 0);
  EXPECT_EQ(std::abs(l[1]), 1);
}

TEST_F(PuzzleTest, CentreHookLinksBothHolesWithOppositeSigns) {
  // Ring plane = card x-z plane at hole height: through both holes, around the bridge.
  Pose centre;
  centre.q = axisAngle(Eigen::Vector3d::UnitX(), 0.5 * M_PI) * axisAngle(Eigen::Vector3d::UnitZ(), 0.5 * M_PI);
  CollisionChecker checker(model.get());
  const CheckResult r = checker.check(withRing(centre));
  EXPECT_TRUE(r.valid) << checker.describe(r);
  const auto l = links(centre);
  EXPECT_EQ(std::abs(l[0]), 1);
  EXPECT_EQ(l[1], -l[0]);
}

TEST_F(PuzzleTest, FreePoseHasNoLinks) {
  Pose away;
  away.p = Eigen::Vector3d(0, 0.1, 0.25);
  CollisionChecker checker(model.get());
  EXPECT_TRUE(checker.isValid(withRing(away)));
  const auto l = links(away);
  EXPECT_EQ(l[0], 0);
  EXPECT_EQ(l[1], 0);
}

TEST_F(PuzzleTest, RingPushedIntoSolidCardCollides) {
  // Hooked pose slid sideways so the crossing lies in the side rim (solid card).
  const Pose inRim = hookedPose(-0.14, 0, puzzle.ring.centreRadius, 0);
  CollisionChecker checker(model.get());
  const CheckResult r = checker.check(withRing(inRim));
  EXPECT_FALSE(r.valid);
  EXPECT_GT(r.depth, 0.001);
  EXPECT_NE(checker.describe(r).find("card"), std::string::npos) << checker.describe(r);
}

TEST_F(PuzzleTest, GapStraddlingTheRimIsFreeOnlyWhenCentred) {
  // Spin so the gap (ring +x) sits at the lower crossing, then raise the crossing into the rim
  // strip above hole_a (card y in [0.025, 0.05]): the card's thickness is inside the gap.
  const double R = puzzle.ring.centreRadius;
  CollisionChecker checker(model.get());
  // At spin = +pi/2 the ring's +x points along card -y (toward the lower crossing).
  const Pose straddle = hookedPose(-0.08, 0.0375, R, 0.5 * M_PI);
  const CheckResult r = checker.check(withRing(straddle));
  EXPECT_TRUE(r.valid) << checker.describe(r);
  // The rim really is inside the gap: without the gap (spin 0) the same place collides.
  EXPECT_FALSE(checker.isValid(withRing(hookedPose(-0.08, 0.0375, R, 0))));
  // 1 mm of play a side over an 80 mm radius: ~0.7 degrees. Half a degree passes ...
  EXPECT_TRUE(checker.isValid(withRing(hookedPose(-0.08, 0.0375, R, 0.5 * M_PI + 0.5 * M_PI / 180))));
  // ... a few degrees of tilt either way collide.
  for (double deg : {-3.0, -1.5, 1.5, 3.0})
    EXPECT_FALSE(checker.isValid(withRing(hookedPose(-0.08, 0.0375, R, 0.5 * M_PI + deg * M_PI / 180))))
        << deg << " degrees";
}

TEST_F(PuzzleTest, CheckerAgreesAcrossThreads) {
  CollisionChecker checker(model.get());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::vector<double>> states;
  for (int i = 0; i < 4000; ++i) {
    Pose p;
    p.p = Eigen::Vector3d(0.2 * u(rng), 0.15 * u(rng), 0.06 * u(rng));
    p.q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    states.push_back(withRing(p));
  }
  std::vector<int> serial(states.size()), parallel(states.size());
  for (size_t i = 0; i < states.size(); ++i) serial[i] = checker.isValid(states[i]);
  auto work = [&](size_t first) {
    for (size_t i = first; i < states.size(); i += 2) parallel[i] = checker.isValid(states[i]);
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(serial, parallel);
  const long nValid = std::count(serial.begin(), serial.end(), 1);
  EXPECT_GT(nValid, 100);  // both answers occur, so agreement means something
  EXPECT_LT(nValid, static_cast<long>(states.size()) - 100);
}

TEST_F(PuzzleTest, AllowanceIgnoresOnlyTheNamedPair) {
  const Pose inRim = hookedPose(-0.14, 0, puzzle.ring.centreRadius, 0);
  CollisionChecker checker(model.get());
  ContactAllowance allow(model.get());
  const std::vector<int> ring{puzzle.ringBody}, card{puzzle.cardBody}, stand{puzzle.standBody};
  allow.allow(ring, stand);
  EXPECT_FALSE(checker.isValid(withRing(inRim), &allow));
  allow.allow(ring, card);
  EXPECT_TRUE(checker.isValid(withRing(inRim), &allow));
}

TEST_F(PuzzleTest, ClearanceIsAppliedToACopyOnly) {
  // 0.5 mm clear of the card face: free without clearance, offending with 1 mm clearance.
  Pose nearFace;
  nearFace.p = Eigen::Vector3d(0, -0.1, 0.0025 + 0.006 + 0.0005);
  nearFace.q = Eigen::Quaterniond::Identity();
  CollisionChecker plain(model.get());
  CollisionChecker padded(model.get(), {.tolerance = 0, .clearance = 0.001});
  EXPECT_TRUE(plain.isValid(withRing(nearFace)));
  EXPECT_FALSE(padded.isValid(withRing(nearFace)));
  EXPECT_EQ(model->geom_margin[0], 0.0);
}

TEST(PuzzleModel, MissingPartsAreNamed) {
  EXPECT_THROW(loadModel("/nonexistent/model.xml"), tangle::InputError);
  // A model without the puzzle: the error names the missing part.
  ModelPtr m = loadModel(sourcePath("tests/fixtures/no_puzzle.xml"));
  try {
    Puzzle::find(m.get(), "no_puzzle.xml");
    FAIL() << "expected an InputError";
  } catch (const tangle::InputError& e) {
    EXPECT_EQ(e.where(), "no_puzzle.xml");
    EXPECT_EQ(e.field(), "body 'card'");
  }
}
