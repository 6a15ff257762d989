// The roadmap made from the geometry alone (tangle roadmap auto): deterministic for a seed, the
// shipped file is exactly what it builds, it covers every hook site with both signs, and on two
// other puzzle geometries (scripts/gen_puzzle.py variants) it answers random instances of every
// problem type, each path re-checked densely by the test-side checker; `roadmap show` draws it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <random>

#include "planner/object/auto_roadmap.hpp"
#include "planner/object/hook_sampler.hpp"
#include "planner/object/ring_problem.hpp"
#include "render/png_writer.hpp"
#include "sim/error.hpp"
#include "tests/ring_path_check.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

std::shared_ptr<RingWorld> worldOf(const std::string& relative) {
  const std::string model = sim::sourcePath(relative);
  return std::make_shared<RingWorld>(sim::loadModel(model), model);
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Builds with the default options and `seed`; prints what the build took.
std::shared_ptr<Roadmap> build(const std::shared_ptr<RingWorld>& world, std::uint64_t seed, const char* what) {
  AutoRoadmapOptions o;
  o.seed = seed;
  auto r = std::make_shared<Roadmap>();
  const double c0 = cpuSeconds();
  const auto rep = buildAutoRoadmap(world, {}, o, ompl::base::plannerNonTerminatingCondition(), *r);
  std::printf("%s: %d vertices, %d edges, %zu sites, %.2f s wall, %.2f s CPU\n", what, r->vertexCount(), r->edgeCount(),
              rep.sites.size(), rep.seconds, cpuSeconds() - c0);
  EXPECT_TRUE(rep.connected) << rep.message;
  EXPECT_EQ(r->componentCount(), 1);
  return r;
}

// Every site, both signs: some vertex hooked there (its linking numbers).
void expectEverySiteCovered(const std::shared_ptr<RingWorld>& world, const Roadmap& r) {
  const HookSampler sampler(world);
  for (const HookSite& site : sampler.sites())
    for (int sign : {1, -1}) {
      int hooked = 0;
      for (int v = 0; v < r.vertexCount(); ++v) hooked += world->linking(r.vertex(v)) == site.linking(sign);
      EXPECT_GT(hooked, 0) << site.name << " sign " << sign;
    }
}

}  // namespace

TEST(AutoRoadmap, SameSeedSameRoadmap) {
  auto world = worldOf("models/puzzle/ring_card.xml");
  const auto a = build(world, 7, "seed 7"), b = build(world, 7, "seed 7 again");
  ASSERT_EQ(a->vertexCount(), b->vertexCount());
  ASSERT_EQ(a->edgeCount(), b->edgeCount());
  for (int v = 0; v < a->vertexCount(); ++v) ASSERT_EQ(a->vertex(v).toArray7(), b->vertex(v).toArray7()) << v;
  for (int e = 0; e < a->edgeCount(); ++e) {
    ASSERT_EQ(a->edges()[e].a, b->edges()[e].a);
    ASSERT_EQ(a->edges()[e].b, b->edges()[e].b);
  }
  EXPECT_EQ(a->contentHash(), b->contentHash());
}

// scenarios/roadmaps/ring_card.yaml is `tangle roadmap auto models/puzzle/ring_card.xml --seed 1`.
TEST(AutoRoadmap, ShippedRoadmapIsWhatAutoBuilds) {
  auto world = worldOf("models/puzzle/ring_card.xml");
  const auto built = build(world, 1, "shipped");
  const Roadmap shipped = Roadmap::load(sim::sourcePath("scenarios/roadmaps/ring_card.yaml"));
  EXPECT_EQ(built->contentHash(), shipped.contentHash()) << "regenerate it (docs/ring-planner.md)";
  EXPECT_EQ(shipped.storedHash, shipped.contentHash());
  expectEverySiteCovered(world, shipped);
}

class AutoRoadmapOnVariant : public ::testing::TestWithParam<std::string> {};

TEST_P(AutoRoadmapOnVariant, SolvesRandomInstancesOfEveryProblemType) {
  auto world = worldOf("models/puzzle/variants/" + GetParam() + "/ring_card.xml");
  const HookSampler sampler(world);
  EXPECT_EQ(sampler.sites().size(), 5u);
  const auto roadmap = build(world, 1, GetParam().c_str());
  expectEverySiteCovered(world, *roadmap);
  std::mt19937_64 rng(3);
  for (Problem p : {Problem::TakeOut, Problem::ChangeHole, Problem::FlipReinsert, Problem::CenterHook})
    for (int k = 0; k < 3; ++k) {
      const auto inst = sampler.instance(p, rng);
      ASSERT_TRUE(inst) << problemName(p);
      RingPlanner planner(world, roadmap, {}, 10 + k);
      const auto r = planner.query(inst->start, inst->goal, ompl::base::timedPlannerTerminationCondition(30));
      ASSERT_TRUE(r.solved) << GetParam() << " " << problemName(p) << " " << inst->startSite << " -> " << inst->goalSite
                            << ": " << r.failure;
      ringcheck::expectPathValid(*world, p, inst->start, inst->goal, r.path, GetParam() + " " + problemName(p));
    }
}

INSTANTIATE_TEST_SUITE_P(Variants, AutoRoadmapOnVariant, ::testing::Values("wide_holes", "small_ring"));

// `tangle roadmap show` draws a roadmap's vertices coloured by component: a roadmap of two
// components shows the first two palette colours, an empty card none of them.
TEST(RoadmapShow, DrawsEveryComponentInItsColour) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string file = (dir / "tangle_show_two.yaml").string(), png = (dir / "tangle_show_two.png").string();
  Roadmap r;
  for (const char* spec : {"-0.08,0.08,0:x0y90z180", "0.08,0.08,0:x0y90z180", "0.08,0.155,0:x90y90z180"})
    r.addVertex(parsePoseSpec(spec, "t", "v"));
  r.addEdge(1, 2);  // components {1, 2} (blue, the largest) and {0} (red)
  r.save(file);
  const std::string cmd = std::string(TANGLE_BINARY) + " roadmap show " + file + " --out " + png + " --size 640x480 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const render::Image img = render::readPng(png);
  ASSERT_EQ(img.width, 640);
  int blue = 0, red = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const int R = img.rgb[i], G = img.rgb[i + 1], B = img.rgb[i + 2];
    blue += B > 120 && B > 2 * R && B > G + 40;
    red += R > 120 && R > 3 * G && R > 3 * B;
  }
  EXPECT_GT(blue, 200);
  EXPECT_GT(red, 100);
  std::filesystem::remove(file);
  std::filesystem::remove(png);
}
