// The committed worlds: models/scene.xml (PR2 + puzzle) and models/puzzle/ring_card.xml (puzzle
// only) load, have the named parts the planners and tools look up, and the scene is free of
// collisions at every keyframe, checked the way `tangle check` does (apps/cmd_check.cpp:
// mj_resetDataKeyframe, then sim::CollisionChecker with its default options, i.e. any overlap
// deeper than 0 is a collision). A keyframe with the ring pushed into the card must fail.
#include <gtest/gtest.h>

#include <span>
#include <string>
#include <vector>

#include "sim/collision.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

using namespace tangle::sim;

namespace {

std::vector<double> keyQpos(const mjModel* m, int key) {
  DataPtr d = makeData(m);
  mj_resetDataKeyframe(m, d.get(), key);
  return {d->qpos, d->qpos + m->nq};
}

std::string bodyOfGeom(const mjModel* m, int geom) {
  const char* n = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[geom]);
  return n ? n : "";
}

class SceneModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sceneModel = loadModel(sourcePath("models/scene.xml"));
    objectModel = loadModel(sourcePath("models/puzzle/ring_card.xml"));
    scene_ = sceneModel.get();
    objects_ = objectModel.get();
  }
  static void TearDownTestSuite() {
    sceneModel.reset();
    objectModel.reset();
  }
  static inline ModelPtr sceneModel, objectModel;  // loaded once for the suite
  static inline const mjModel* scene_ = nullptr;
  static inline const mjModel* objects_ = nullptr;
};

TEST_F(SceneModel, BothWorldsLoad) {
  ASSERT_NE(scene_, nullptr);
  ASSERT_NE(objects_, nullptr);
  EXPECT_GT(scene_->nq, objects_->nq);  // the robot's joints on top of the ring's free joint
  EXPECT_EQ(objects_->nq, 7);
}

TEST_F(SceneModel, PuzzleBodiesAndHolesInBothWorlds) {
  for (const mjModel* m : {scene_, objects_}) {
    for (const char* body : {"card", "ring", "stand"})
      EXPECT_GE(mj_name2id(m, mjOBJ_BODY, body), 0) << "body " << body;
    for (const char* site : {"hole_a", "hole_b"})
      EXPECT_GE(mj_name2id(m, mjOBJ_SITE, site), 0) << "site " << site;
    EXPECT_NO_THROW(Puzzle::find(m, "model"));
  }
}

TEST_F(SceneModel, GripperToolFramesInTheScene) {
  for (const char* site : {"r_gripper_tool_frame", "l_gripper_tool_frame"})
    EXPECT_GE(mj_name2id(scene_, mjOBJ_SITE, site), 0) << "site " << site;
  EXPECT_LT(mj_name2id(objects_, mjOBJ_SITE, "r_gripper_tool_frame"), 0) << "ring_card.xml has no robot";
}

TEST_F(SceneModel, KeyframesHomeSideTucked) {
  for (const char* key : {"home", "side", "tucked"})
    EXPECT_GE(mj_name2id(scene_, mjOBJ_KEY, key), 0) << "key " << key;
}

TEST_F(SceneModel, EveryKeyframeIsCollisionFree) {
  ASSERT_GE(scene_->nkey, 3);
  CollisionChecker checker(scene_);
  for (int k = 0; k < scene_->nkey; ++k) {
    const char* name = mj_id2name(scene_, mjOBJ_KEY, k);
    const CheckResult r = checker.check(keyQpos(scene_, k));
    EXPECT_TRUE(r.valid) << "key '" << (name ? name : "?") << "': " << checker.describe(r);
  }
}

// ring_card.xml has no keyframes: `tangle check` checks qpos0 (the ring hooked through hole_a).
TEST_F(SceneModel, ObjectWorldIsCollisionFreeAtQpos0) {
  EXPECT_EQ(objects_->nkey, 0);
  CollisionChecker checker(objects_);
  const CheckResult r = checker.check(std::span<const double>(objects_->qpos0, static_cast<size_t>(objects_->nq)));
  EXPECT_TRUE(r.valid) << checker.describe(r);
}

// The check above can fail: the home key with the ring slid along the card (world +y) from
// hole_a to the solid bridge between the holes collides, ring against card.
TEST_F(SceneModel, RingMovedIntoTheCardCollides) {
  const int home = mj_name2id(scene_, mjOBJ_KEY, "home");
  ASSERT_GE(home, 0);
  const Puzzle puzzle = Puzzle::find(scene_, "scene.xml");
  std::vector<double> q = keyQpos(scene_, home);
  CollisionChecker checker(scene_);
  ASSERT_TRUE(checker.check(q).valid);

  Pose ring = puzzle.ringPose(q);
  const Pose card = puzzle.cardPose(scene_);
  ring.p.y() = card.p.y();  // hole_a is at card y - 0.08; the bridge is at the card centre
  puzzle.setRingPose(q, ring);
  const CheckResult r = checker.check(q);
  ASSERT_FALSE(r.valid) << "ring through the card bridge was not reported";
  EXPECT_GT(r.depth, 0.001);
  const std::string b1 = bodyOfGeom(scene_, r.geom1), b2 = bodyOfGeom(scene_, r.geom2);
  EXPECT_TRUE((b1 == "ring" && b2 == "card") || (b1 == "card" && b2 == "ring")) << checker.describe(r);
}

}  // namespace
