// Level 1: the shipped roadmap solves the four problems; paths are re-checked here densely with
// the collision checker directly (not the planner's motion validator); roadmap files round-trip;
// moved cards and extra obstacles; Algorithm 1's bookkeeping.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

const char* kProblems[] = {"takeout", "flipreinsert", "changehole", "centerhook"};

Scenario scenario(const std::string& name) { return loadScenario(sim::sourcePath("scenarios/" + name + ".yaml")); }

std::shared_ptr<Roadmap> shippedRoadmap(const Scenario& s) { return std::make_shared<Roadmap>(Roadmap::load(s.roadmap)); }

// Independent check of a card-frame path in `world`'s model: every pose and 8 points between
// consecutive poses, with the checker called directly; ends and spacing as promised.
void expectPathValid(const RingWorld& world, const Scenario& s, const std::vector<sim::Pose>& path) {
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT((path.front().p - s.ringStart.p).norm(), 1e-12);
  EXPECT_LT(sim::angleBetween(path.front().q, s.ringStart.q), 1e-9);
  EXPECT_LT((path.back().p - s.ringGoal.p).norm(), 1e-12);
  EXPECT_LT(sim::angleBetween(path.back().q, s.ringGoal.q), 1e-9);
  sim::CollisionChecker checker(world.model());
  const sim::Puzzle& puzzle = world.puzzle();
  std::vector<double> q(world.model()->qpos0, world.model()->qpos0 + world.model()->nq);
  const double radius = world.ringRadius();
  int bad = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const sim::Pose &a = path[i], &b = path[i + 1];
    const double travel = (a.p - b.p).norm() + radius * sim::angleBetween(a.q, b.q);
    ASSERT_LE(travel, 0.001 + 1e-9) << "poses " << i << "-" << i + 1 << " too far apart";
    ASSERT_LE(sim::angleBetween(a.q, b.q), 0.01 + 1e-9);
    for (int k = 0; k < 8; ++k) {
      const double t = k / 8.0;
      sim::Pose p{a.p + t * (b.p - a.p), a.q.slerp(t, b.q)};
      puzzle.setRingPose(q, world.cardPose() * p);
      bad += !checker.isValid(q);
    }
  }
  puzzle.setRingPose(q, world.cardPose() * path.back());
  bad += !checker.isValid(q);
  EXPECT_EQ(bad, 0) << "colliding poses along the path";
  // The goal's topology is what the problem asks for.
  std::string why;
  EXPECT_TRUE(topologyMatches(s.problem, world.linking(path.front()), world.linking(path.back()), &why)) << why;
}

}  // namespace

TEST(Scenarios, TopologyAndCollisionFreeEnds) {
  for (const char* name : kProblems) {
    const Scenario s = scenario(name);
    auto world = makeRingWorld(s);
    EXPECT_NO_THROW(checkScenarioPoses(s, *world)) << name;
    const auto a = world->linking(s.ringStart), b = world->linking(s.ringGoal);
    switch (s.problem) {
      case Problem::TakeOut:
        EXPECT_EQ(std::abs(a[0]) + std::abs(a[1]), 1);
        EXPECT_EQ(b, (std::array<int, 2>{0, 0}));
        break;
      case Problem::FlipReinsert:
        EXPECT_EQ(std::abs(a[0]) + std::abs(a[1]), 1);
        EXPECT_EQ(b[0], -a[0]);
        EXPECT_EQ(b[1], -a[1]);
        break;
      case Problem::ChangeHole:
        EXPECT_EQ(std::abs(a[0]), 1);
        EXPECT_EQ(std::abs(b[1]), 1);
        EXPECT_EQ(a[1], 0);
        EXPECT_EQ(b[0], 0);
        break;
      case Problem::CenterHook:
        EXPECT_EQ(std::abs(a[0]), 1);
        EXPECT_EQ(a[1], -a[0]);
        EXPECT_EQ(b[0], -a[0]);
        EXPECT_EQ(b[1], -a[1]);
        break;
    }
  }
}

TEST(Scenarios, WrongTopologyIsRejectedNamingTheField) {
  Scenario s = scenario("changehole");
  s.ringGoal = s.ringStart;  // "ChangeHole" back into the same hole
  auto world = makeRingWorld(s);
  try {
    checkScenarioPoses(s, *world);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ring");
    EXPECT_NE(std::string(e.what()).find("other hole"), std::string::npos) << e.what();
  }
}

TEST(RingPlanner, AllFourProblemsSolveOnTwentySeeds) {
  for (const char* name : kProblems) {
    const Scenario s = scenario(name);
    auto world = makeRingWorld(s);
    auto roadmap = shippedRoadmap(s);
    for (int seed = 1; seed <= 20; ++seed) {
      RingPlanner planner(world, roadmap, {}, seed);
      const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
      ASSERT_TRUE(r.solved) << name << " seed " << seed << ": " << r.failure;
      expectPathValid(*world, s, r.path);
    }
  }
}

// A roadmap whose validation key differs from the world's (here: another resolution) is not
// trusted: every vertex, edge and link a route uses is checked lazily in the query. The four
// problems still solve and the paths pass the dense re-check.
TEST(RingPlanner, UntrustedRoadmapIsCheckedLazilyAndStillSolves) {
  for (const char* name : kProblems) {
    const Scenario s = scenario(name);
    auto world = makeRingWorld(s);
    RingPlannerParams params;
    params.resolution = 0.0008;
    RingPlanner planner(world, shippedRoadmap(s), params, 1);
    const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
    ASSERT_TRUE(r.solved) << name << ": " << r.failure;
    expectPathValid(*world, s, r.path);
  }
}

TEST(RingPlanner, SameSeedSamePath) {
  const Scenario s = scenario("centerhook");
  auto world = makeRingWorld(s);
  auto roadmap = shippedRoadmap(s);
  RingPlanner a(world, roadmap, {}, 5), b(world, roadmap, {}, 5);
  const auto ra = a.query(s.ringStart, s.ringGoal, ompl::base::plannerNonTerminatingCondition());
  const auto rb = b.query(s.ringStart, s.ringGoal, ompl::base::plannerNonTerminatingCondition());
  ASSERT_EQ(ra.path.size(), rb.path.size());
  for (size_t i = 0; i < ra.path.size(); ++i) EXPECT_EQ(ra.path[i].toArray7(), rb.path[i].toArray7());
}

TEST(RingPlanner, MovedCardStillSolves) {
  Scenario s = scenario("changehole");
  s.hasCardPose = true;
  s.cardPose.p = Eigen::Vector3d(0.5, 0.3, 1.2);
  s.cardPose.q = sim::axisAngle(Eigen::Vector3d(0.3, -1, 0.5), 1.1) * Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);
  auto world = makeRingWorld(s);
  EXPECT_LT((world->cardPose().p - s.cardPose.p).norm(), 1e-12);
  RingPlanner planner(world, shippedRoadmap(s), {}, 1);
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(10));
  ASSERT_TRUE(r.solved) << r.failure;
  expectPathValid(*world, s, r.path);
}

TEST(RingPlanner, ObstacleAcrossTheDefaultPathIsAvoidedOrFailsInTime) {
  Scenario s = scenario("takeout");
  // First, the default path; then a slab across its middle, in the card frame.
  auto plainWorld = makeRingWorld(s);
  RingPlanner plain(plainWorld, shippedRoadmap(s), {}, 1);
  const auto first = plain.query(s.ringStart, s.ringGoal, ompl::base::plannerNonTerminatingCondition());
  ASSERT_TRUE(first.solved);
  const sim::Pose mid = first.path[first.path.size() / 2];
  Obstacle o;
  o.name = "slab";
  o.kind = Obstacle::Kind::Box;
  o.inCardFrame = true;
  o.pose.p = mid * Eigen::Vector3d(-plainWorld->puzzle().ring.centreRadius, 0, 0);  // on the tube
  o.size = {0.01, 0.01, 0.01};
  s.obstacles.push_back(o);
  auto world = makeRingWorld(s);
  ASSERT_TRUE(world->hasExtraObstacles());
  ASSERT_FALSE(world->isValid(mid));  // the obstacle really blocks the old path
  RingPlanner planner(world, shippedRoadmap(s), {}, 1);
  const double limit = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(limit));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, limit * 1.1 + 0.05);
  if (r.solved) {
    expectPathValid(*world, s, r.path);
  } else {
    EXPECT_FALSE(r.failure.empty());
  }
}

// The far test in RingWorld::check (no MuJoCo for a ring far from everything) never changes an
// answer: compared with a plain checker at the same clearance on poses near and far from the card.
TEST(RingWorld, FarTestAgreesWithTheCollisionChecker) {
  const Scenario s = scenario("takeout");
  auto world = makeRingWorld(s);
  sim::CollisionChecker checker(world->model(), sim::CheckerOptions{0.0, world->clearance()});
  std::vector<double> q(world->model()->qpos0, world->model()->qpos0 + world->model()->nq);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const long far0 = world->farChecks();
  int valid = 0;
  for (int i = 0; i < 4000; ++i) {
    const double scale = i % 2 ? 0.12 : 0.35;  // half close to the card, half spread out
    sim::Pose p{Eigen::Vector3d(scale * u(rng), scale * u(rng), scale * u(rng)), Eigen::Quaterniond::UnitRandom()};
    world->puzzle().setRingPose(q, world->cardPose() * p);
    const bool expected = checker.isValid(q);
    ASSERT_EQ(world->isValid(p), expected) << "pose " << i;
    valid += expected;
  }
  const long far = world->farChecks() - far0;
  EXPECT_GT(far, 100);         // the test does decide poses ...
  EXPECT_LT(far, valid);       // ... but only valid ones, and not all of them
}

// ringSweep bounds the travel of every ring point along a motion (so checking every
// `resolution` of it keeps consecutive checks <= resolution apart for every point), and is never
// more than ringTravel. Measured on points of the ring's surface, independently of the bound.
TEST(RingSpace, SweepBoundsTheTravelOfEveryRingPoint) {
  const Scenario s = scenario("centerhook");
  auto world = makeRingWorld(s);
  const double radius = world->ringRadius(), rho = world->puzzle().ring.centreRadius, tube = world->puzzle().ring.tubeRadius;
  std::vector<Eigen::Vector3d> points;  // on the torus the capsules approximate (ring frame)
  for (int a = 0; a < 24; ++a)
    for (int b = 0; b < 6; ++b) {
      const double al = a * M_PI / 12, be = b * M_PI / 3;
      const Eigen::Vector3d radial(std::cos(al), std::sin(al), 0);
      points.push_back((rho + tube * std::cos(be)) * radial + Eigen::Vector3d(0, 0, tube * std::sin(be)));
    }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double tightest = 0;
  for (int m = 0; m < 150; ++m) {
    const sim::Pose a{Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), Eigen::Quaterniond::UnitRandom()};
    sim::Pose b{a.p + Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)), Eigen::Quaterniond::UnitRandom()};
    if (m % 3 == 0) b.q = (sim::axisAngle(Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.3 * u(rng)) * a.q).normalized();
    if (m % 3 == 1) b.p = a.p + 0.05 * u(rng) * (b.q * a.q.conjugate()).vec().normalized();  // along the axis
    const double sweep = ringSweep(a, b, radius);
    EXPECT_LE(sweep, ringTravel(a, b, radius) + 1e-12);
    double worst = 0;
    for (const auto& r : points) {
      double length = 0;  // the point's path, as a polygon of 200 chords (<= the arc length)
      Eigen::Vector3d prev = a * r;
      for (int k = 1; k <= 200; ++k) {
        const Eigen::Vector3d x = interpolate(a, b, k / 200.0) * r;
        length += (x - prev).norm();
        prev = x;
      }
      worst = std::max(worst, length);
    }
    EXPECT_LE(worst, sweep * (1 + 1e-9) + 1e-12) << "motion " << m;
    tightest = std::max(tightest, worst / sweep);
  }
  EXPECT_GT(tightest, 0.97);  // and it is not loose
}

TEST(Roadmap, FileRoundTripKeepsVerticesEdgesAndComponents) {
  const Scenario s = scenario("takeout");
  const Roadmap a = Roadmap::load(s.roadmap);
  Roadmap extra = a;
  // A second component so the round trip has something to keep apart.
  extra.addVertex(sim::Pose{Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5)});
  extra.notes.push_back("test: one isolated vertex, a note with: a colon");
  const auto path = std::filesystem::temp_directory_path() / "tangle_roadmap_roundtrip.yaml";
  extra.save(path.string());
  const Roadmap b = Roadmap::load(path.string());
  ASSERT_EQ(b.vertexCount(), extra.vertexCount());
  ASSERT_EQ(b.edgeCount(), extra.edgeCount());
  EXPECT_EQ(b.componentCount(), 2);
  EXPECT_EQ(b.notes, extra.notes);
  EXPECT_EQ(b.geometry, extra.geometry);
  for (int v = 0; v < b.vertexCount(); ++v) EXPECT_EQ(b.vertex(v).toArray7(), extra.vertex(v).toArray7());
  for (int e = 0; e < b.edgeCount(); ++e) {
    EXPECT_EQ(b.edges()[e].a, extra.edges()[e].a);
    EXPECT_EQ(b.edges()[e].b, extra.edges()[e].b);
  }
  for (int u = 0; u < b.vertexCount(); ++u)
    for (int v = 0; v < b.vertexCount(); v += 7)
      EXPECT_EQ(b.component(u) == b.component(v), extra.component(u) == extra.component(v));
  std::filesystem::remove(path);
}

TEST(Roadmap, ShippedRoadmapIsSmallConnectedAndValid) {
  const Scenario s = scenario("takeout");
  const Roadmap r = Roadmap::load(s.roadmap);
  EXPECT_EQ(r.componentCount(), 1);
  EXPECT_LE(r.vertexCount(), 200);
  auto world = makeRingWorld(s);
  EXPECT_EQ(r.geometry.rfind(world->geometryFingerprint(), 0), 0u) << r.geometry;
  for (int v = 0; v < r.vertexCount(); ++v) EXPECT_TRUE(world->isValid(r.vertex(v))) << "vertex " << v;
}

TEST(GrowRoadmap, Algorithm1AddsInterestingPairsAndDiscardsLinkedOnes) {
  const Scenario s = scenario("changehole");
  auto world = makeRingWorld(s);
  auto roadmap = std::make_shared<Roadmap>();
  RingPlanner planner(world, roadmap, {}, 3);
  // Two free poses on either side of the card: not linked (empty roadmap) -> added, connected.
  const sim::Pose front = parsePoseSpec("0,0.1,-0.25:x-90", "t", "a"), back = parsePoseSpec("0,0.1,0.25:x-90", "t", "b");
  const GrowReport r1 = planner.grow(front, back, ompl::base::timedPlannerTerminationCondition(10));
  EXPECT_TRUE(r1.interesting);
  EXPECT_TRUE(r1.connected) << r1.message;
  EXPECT_GE(roadmap->vertexCount(), 2);
  EXPECT_EQ(roadmap->componentCount(), 1);
  // The same pair again links to one component: not interesting, nothing added.
  const int before = roadmap->vertexCount();
  const GrowReport r2 = planner.grow(front, back, ompl::base::timedPlannerTerminationCondition(10));
  EXPECT_FALSE(r2.interesting);
  EXPECT_EQ(roadmap->vertexCount(), before);
  // A hooked pose cannot be linked (narrow passage): it starts a component of its own.
  int linked = -1;
  planner.addVertex(s.ringStart, &linked);
  EXPECT_EQ(linked, 0);
  EXPECT_EQ(roadmap->componentCount(), 2);
  // A pose in collision is refused.
  EXPECT_THROW(planner.addVertex(parsePoseSpec("-0.14,0.08,0:y90z180", "t", "c")), std::invalid_argument);
}

TEST(RingPlanner, FailureSaysWhyAndHonoursTheTimeLimit) {
  const Scenario s = scenario("takeout");
  auto world = makeRingWorld(s);
  // An empty roadmap cannot get a hooked ring off the card.
  RingPlanner planner(world, std::make_shared<Roadmap>(), {}, 1);
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(1.0));
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.failure.find("roadmap"), std::string::npos) << r.failure;
  EXPECT_LT(r.seconds, 1.1);
}
