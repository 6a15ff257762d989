// Models compiled once per solve (planner/scene_models.hpp) and the worlds a solve and its
// replans share (planner/manipulation/solve_context.hpp): a moved card gets worlds on copies,
// not compiles; the copies put the card where asked; obstacles sit where both levels see them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "planner/manipulation/solve_context.hpp"
#include "planner/scene_models.hpp"
#include "sim/error.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

namespace fs = std::filesystem;
using namespace tangle;

namespace {

std::string src(const std::string& rel) { return std::string(TANGLE_SOURCE_DIR) + "/" + rel; }

double apart(const sim::Pose& a, const sim::Pose& b) { return (a.p - b.p).norm() + sim::angleBetween(a.q, b.q); }

// World position of static body `name` (a child of the world).
Eigen::Vector3d bodyPos(const mjModel* m, const std::string& name) {
  const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
  EXPECT_GE(b, 0) << name;
  return b < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(m->body_pos + 3 * b);
}

}  // namespace

TEST(SolveContext, AMovedCardGetsWorldsWithoutCompiling) {
  const planner::Scenario s = planner::loadScenario(src("scenarios/takeout.yaml"));
  ASSERT_TRUE(s.hasCardPose);
  planner::SolveContext ctx(s);
  const auto ring0 = ctx.ringWorld(nullptr);
  const auto manip0 = ctx.manipWorld(nullptr);
  EXPECT_EQ(ctx.models().compiles(), 2);
  EXPECT_LT(apart(manip0->cardPose(), s.cardPose), 1e-12);
  EXPECT_LT(apart(ring0->cardPose(), s.cardPose), 1e-12);
  // The same placement again: the same worlds (a replan's seed retries share them).
  EXPECT_EQ(ctx.ringWorld(&s.cardPose), ring0);
  EXPECT_EQ(ctx.manipWorld(&s.cardPose), manip0);
  EXPECT_EQ(ctx.roadmap(), ctx.roadmap());

  sim::Pose moved = s.cardPose;
  moved.p += Eigen::Vector3d(0.01, -0.004, 0.002);
  const auto ring1 = ctx.ringWorld(&moved);
  const auto manip1 = ctx.manipWorld(&moved);
  EXPECT_NE(ring1, ring0);
  EXPECT_NE(manip1, manip0);
  EXPECT_EQ(ctx.models().compiles(), 2) << "a moved card compiled a model again";
  EXPECT_LT(apart(manip1->cardPose(), moved), 1e-12);
  EXPECT_LT(apart(ring1->cardPose(), moved), 1e-12);
  // The first worlds keep their card; a world back at the scenario's card is made from a copy.
  EXPECT_LT(apart(manip0->cardPose(), s.cardPose), 1e-12);
  const auto manip2 = ctx.manipWorld(nullptr);
  EXPECT_LT(apart(manip2->cardPose(), s.cardPose), 1e-12);
  EXPECT_EQ(ctx.models().compiles(), 2);
  // The saved model is only the one compiled by the call that saves it.
  EXPECT_THROW(ctx.manipWorld(nullptr, "/tmp/never.xml"), std::logic_error);
}

TEST(SceneModels, ObstaclesSitWhereBothLevelsSeeThem) {
  planner::Scenario s = planner::loadScenario(src("tests/fixtures/bad_input/scen_takeout_caged.yaml"));
  ASSERT_FALSE(s.obstacles.empty());
  s.hasCardPose = false;  // the models' own card placement, read once from the object model
  planner::SceneModels models(s);
  const sim::ModelPtr object = models.takeObject();
  const sim::ModelPtr scene = models.takeScene();
  EXPECT_EQ(models.compiles(), 3);  // the object model once without obstacles, for the card pose
  for (const auto& ob : s.obstacles) {
    const std::string name = "obstacle_" + ob.name;
    EXPECT_LT((bodyPos(object.get(), name) - bodyPos(scene.get(), name)).norm(), 1e-12) << name;
  }
  const sim::Pose card = sim::Puzzle::find(object.get(), s.objectModel).cardPose(object.get());
  EXPECT_LT(apart(card, models.obstacleCard()), 1e-12);
  EXPECT_THROW(models.takeScene(), std::logic_error);
}

TEST(SceneModels, ModelsThatPlaceTheCardApartAreAnInputError) {
  // An object model whose card sits 1 cm further along x than the scene's, and obstacles placed
  // in the card's frame: no card_pose can say where they are.
  const fs::path dir = fs::temp_directory_path() / ("tangle_scene_models_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"puzzle.xml", "ring_card.xml"}) fs::copy_file(src(std::string("models/puzzle/") + f), dir / f);
  std::ifstream in(dir / "puzzle.xml");
  std::string xml{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  in.close();
  const std::string from = "<body name=\"card\" pos=\"0.65 0 0.95\"";
  ASSERT_NE(xml.find(from), std::string::npos);
  xml.replace(xml.find(from), from.size(), "<body name=\"card\" pos=\"0.66 0 0.95\"");
  std::ofstream(dir / "puzzle.xml") << xml;
  planner::Scenario s = planner::loadScenario(src("tests/fixtures/bad_input/scen_takeout_caged.yaml"));
  s.hasCardPose = false;
  s.objectModel = (dir / "ring_card.xml").string();
  planner::SceneModels models(s);
  EXPECT_NO_THROW(models.takeObject());
  try {
    models.takeScene();
    ADD_FAILURE() << "obstacles placed for two card poses";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "card_pose") << e.what();
  }
  fs::remove_all(dir);
}
