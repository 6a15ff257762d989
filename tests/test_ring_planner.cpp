// Level 1: the shipped roadmap solves the four problems; paths are re-checked here densely with
// the collision checker directly (not the planner's motion validator); roadmap files round-trip
// and are trusted only when their content hash matches; moved cards and extra obstacles;
// Algorithm 1's bookkeeping; the query-time growth (side-bar instances the paper's roadmap does
// not cover, the time limit, the given roadmap left unchanged).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"
#include "tests/ring_path_check.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

const char* kProblems[] = {"takeout", "flipreinsert", "changehole", "centerhook"};

Scenario scenario(const std::string& name) { return loadScenario(sim::sourcePath("scenarios/" + name + ".yaml")); }

std::shared_ptr<Roadmap> shippedRoadmap(const Scenario& s) { return std::make_shared<Roadmap>(Roadmap::load(s.roadmap)); }

// Independent check of a card-frame path in `world`'s model (tests/ring_path_check.hpp).
void expectPathValid(const RingWorld& world, const Scenario& s, const std::vector<sim::Pose>& path) {
  ringcheck::expectPathValid(world, s.problem, s.ringStart, s.ringGoal, path, s.name);
}

// The paper's mode: the human-grown roadmap (scripts/grow_roadmap.sh).
std::shared_ptr<Roadmap> paperRoadmap() {
  return std::make_shared<Roadmap>(Roadmap::load(sim::sourcePath("scenarios/roadmaps/ring_card_paper.yaml")));
}

// The side-bar TakeOut: hooked around hole_a's outer side bar.
Scenario sideBarTakeOut() {
  Scenario s = scenario("takeout");
  s.ringStart = parsePoseSpec("-0.16,0,0:x90z70", "test", "start");
  return s;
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
    // The paper's human-grown roadmap still answers them too.
    for (int seed = 1; seed <= 5; ++seed) {
      roadmap = paperRoadmap();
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

TEST(Roadmap, ShippedRoadmapsAreConnectedValidAndTrusted) {
  const Scenario s = scenario("takeout");
  auto world = makeRingWorld(s);
  for (const auto& r : {Roadmap::load(s.roadmap), *paperRoadmap()}) {
    EXPECT_EQ(r.componentCount(), 1);
    EXPECT_LE(r.vertexCount(), 1500);
    EXPECT_TRUE(r.validated) << "content hash";
    EXPECT_EQ(r.geometry.rfind(world->geometryFingerprint(), 0), 0u) << r.geometry;
    EXPECT_TRUE(RingPlanner(world, std::make_shared<Roadmap>(r), {}, 1).trustsRoadmap());
    for (int v = 0; v < r.vertexCount(); ++v) EXPECT_TRUE(world->isValid(r.vertex(v))) << "vertex " << v;
  }
}

// A roadmap is trusted only while its content is what was validated: a hand-edited vertex (or a
// file without the hash) makes every edge a query uses re-checked; the query still answers
// correctly, and growing such a roadmap is refused.
TEST(Roadmap, HandEditedVertexIsNotTrusted) {
  const Scenario s = scenario("flipreinsert");
  auto world = makeRingWorld(s);
  const auto dir = std::filesystem::temp_directory_path();
  const auto path = (dir / "tangle_roadmap_edited.yaml").string();
  paperRoadmap()->save(path);
  // Move one vertex by 3 cm in the text, as a person editing the file would.
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("vertices:\n  - [") + std::string("vertices:\n  - [").size();
  ASSERT_NE(at, std::string::npos);
  const size_t comma = text.find(',', at);
  const double x = std::stod(text.substr(at, comma - at));
  text.replace(at, comma - at, std::to_string(x + 0.03));
  std::ofstream(path) << text;
  auto edited = std::make_shared<Roadmap>(Roadmap::load(path));
  EXPECT_FALSE(edited->validated);
  EXPECT_NE(edited->storedHash, edited->contentHash());
  RingPlanner planner(world, edited, {}, 1);
  EXPECT_FALSE(planner.trustsRoadmap());
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
  ASSERT_TRUE(r.solved) << r.failure;
  expectPathValid(*world, s, r.path);
  EXPECT_THROW(planner.addVertex(parsePoseSpec("0,0.3,0.25:x-90", "t", "p")), std::invalid_argument);
  // Without the hash line: readable, not trusted.
  text.erase(text.find("content_hash:"), text.find('\n', text.find("content_hash:")) - text.find("content_hash:") + 1);
  std::ofstream(path) << text;
  const Roadmap old = Roadmap::load(path);
  EXPECT_FALSE(old.validated);
  EXPECT_TRUE(old.storedHash.empty());
  // The unedited file is trusted, and saving an untrusted roadmap never stamps it.
  paperRoadmap()->save(path);
  EXPECT_TRUE(Roadmap::load(path).validated);
  edited->save(path);
  EXPECT_FALSE(Roadmap::load(path).validated);
  std::filesystem::remove(path);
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
  // Without query-time growth an empty roadmap cannot get a hooked ring off the card.
  RingPlannerParams params;
  params.growAtQuery = false;
  RingPlanner planner(world, std::make_shared<Roadmap>(), params, 1);
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(1.0));
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.failedPhase, "roadmap search");
  EXPECT_NE(r.failure.find("roadmap is empty"), std::string::npos) << r.failure;
  EXPECT_LT(r.seconds, 1.1);
}

// The instance: hooked around hole_a's outer side bar. The shipped roadmap (built from the
// geometry) covers it; the paper's human-grown one does not, so the query grows a copy of it.
TEST(Level1, SideBarTakeOutIsSolved) {
  const Scenario s = sideBarTakeOut();
  auto world = makeRingWorld(s);
  ASSERT_NO_THROW(checkScenarioPoses(s, *world));
  for (const bool paper : {false, true}) {
    auto roadmap = paper ? paperRoadmap() : shippedRoadmap(s);
    const int vertices = roadmap->vertexCount();
    RingPlanner planner(world, roadmap, {}, 1);
    const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
    ASSERT_TRUE(r.solved) << (paper ? "paper: " : "shipped: ") << r.failure;
    expectPathValid(*world, s, r.path);
    EXPECT_EQ(roadmap->vertexCount(), vertices);  // the given roadmap is never grown
    if (paper) {
      EXPECT_EQ(r.answeredBy, "roadmap + query-time growth");
      EXPECT_GT(r.grownVertices, 0);
      ASSERT_TRUE(r.grownRoadmap);
      EXPECT_EQ(r.grownRoadmap->vertexCount(), vertices + r.grownVertices);
      EXPECT_FALSE(r.growthPlanner.empty());
    }
  }
}

// Side bar of hole_a to the rim above hole_b (hole_b's default hook), through both roadmaps.
TEST(Level1, SideBarToRimChangeHoleIsSolved) {
  Scenario s = scenario("changehole");
  s.ringStart = parsePoseSpec("-0.16,0,0:x90z70", "test", "start");
  s.ringGoal = parsePoseSpec("0.08,0.08,0:x30y90z180", "test", "goal");
  auto world = makeRingWorld(s);
  ASSERT_NO_THROW(checkScenarioPoses(s, *world));
  for (const bool paper : {false, true}) {
    RingPlanner planner(world, paper ? paperRoadmap() : shippedRoadmap(s), {}, 2);
    const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
    ASSERT_TRUE(r.solved) << r.failure;
    expectPathValid(*world, s, r.path);
  }
}

// A query that grows is reproducible: same seed, same grown roadmap and path; the grown roadmap
// saves and reloads (its new edges were validated in this world) and then answers at once.
TEST(QueryTimeGrowth, SameSeedSamePathAndTheGrownRoadmapIsReusable) {
  const Scenario s = sideBarTakeOut();
  auto world = makeRingWorld(s);
  auto roadmap = paperRoadmap();
  RingPlanner a(world, roadmap, {}, 4), b(world, roadmap, {}, 4);
  const auto ra = a.query(s.ringStart, s.ringGoal, ompl::base::plannerNonTerminatingCondition());
  const auto rb = b.query(s.ringStart, s.ringGoal, ompl::base::plannerNonTerminatingCondition());
  ASSERT_TRUE(ra.solved && rb.solved);
  ASSERT_EQ(ra.path.size(), rb.path.size());
  for (size_t i = 0; i < ra.path.size(); ++i) EXPECT_EQ(ra.path[i].toArray7(), rb.path[i].toArray7());
  ASSERT_TRUE(ra.grownRoadmap);
  EXPECT_EQ(ra.grownRoadmap->contentHash(), rb.grownRoadmap->contentHash());
  const auto path = (std::filesystem::temp_directory_path() / "tangle_grown.yaml").string();
  ra.grownRoadmap->save(path);
  auto grown = std::make_shared<Roadmap>(Roadmap::load(path));
  EXPECT_TRUE(grown->validated);  // the paper's roadmap was trusted, the new edges were checked
  RingPlanner again(world, grown, {}, 4);
  const auto r = again.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
  ASSERT_TRUE(r.solved) << r.failure;
  EXPECT_EQ(r.grownVertices, 0);
  expectPathValid(*world, s, r.path);
  std::filesystem::remove(path);
}

// An instance with no solution: the goal is boxed in by six slabs. The query-time growth runs
// until the time limit, stops there, and says which phase failed.
TEST(QueryTimeGrowth, HonoursTheTimeLimit) {
  Scenario s = scenario("takeout");
  const Eigen::Vector3d g = s.ringGoal.p;
  const double inner = 0.1, t = 0.005;  // the ring's bounding radius is 86 mm
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      Obstacle o;
      o.name = "wall" + std::to_string(axis) + (side > 0 ? "p" : "m");
      o.kind = Obstacle::Kind::Box;
      o.inCardFrame = true;
      o.pose.p = g;
      o.pose.p[axis] += side * (inner + t);
      o.size = {inner + 2 * t, inner + 2 * t, inner + 2 * t};
      o.size[axis] = t;
      s.obstacles.push_back(o);
    }
  auto world = makeRingWorld(s);
  ASSERT_TRUE(world->isValid(s.ringGoal));
  for (const double limit : {0.5, 2.0}) {
    RingPlanner planner(world, shippedRoadmap(s), {}, 1);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(limit));
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_FALSE(r.solved);
    EXPECT_EQ(r.failedPhase, "query-time growth") << r.failure;
    EXPECT_GT(r.growthSamples, 0);
    EXPECT_GT(took, 0.8 * limit);  // it did use the time
    EXPECT_LT(took, 1.1 * limit + 0.05) << "limit " << limit;
  }
}
