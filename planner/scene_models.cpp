#include "planner/scene_models.hpp"

#include <cstdio>

#include "sim/error.hpp"
#include "sim/puzzle.hpp"

namespace tangle::planner {

sim::ModelPtr SceneModels::compile(const std::string& file) {
  ++compiles_;
  if (s_.obstacles.empty()) return sim::loadModel(file);
  return sim::loadModelWithExtras(file, obstacleXml(s_, obstacleCard()), s_.path);
}

const sim::Pose& SceneModels::obstacleCard() {
  if (!obstacleCard_) {
    if (s_.hasCardPose) {
      obstacleCard_ = s_.cardPose;
    } else if (object_) {
      obstacleCard_ = sim::Puzzle::find(object_.get(), s_.objectModel).cardPose(object_.get());
    } else {  // read from the object model as it places the card (without obstacles: they need it)
      ++compiles_;
      const sim::ModelPtr plain = sim::loadModel(s_.objectModel);
      obstacleCard_ = sim::Puzzle::find(plain.get(), s_.objectModel).cardPose(plain.get());
    }
  }
  return *obstacleCard_;
}

const mjModel& SceneModels::object() {
  if (!object_) object_ = compile(s_.objectModel);
  return *object_;
}

const mjModel& SceneModels::scene() {
  if (scene_) return *scene_;
  sim::ModelPtr m = compile(s_.sceneModel);
  if (!s_.obstacles.empty() && !s_.hasCardPose) {
    const sim::Pose own = sim::Puzzle::find(m.get(), s_.sceneModel).cardPose(m.get());
    const sim::Pose& placed = obstacleCard();
    const double dp = (own.p - placed.p).norm(), da = sim::angleBetween(own.q, placed.q);
    if (dp > 1e-9 || da > 1e-9) {
      char what[160];
      std::snprintf(what, sizeof what, "%.3g m / %.3g rad", dp, da);
      throw InputError(s_.path, "card_pose",
                       "the scene model places the card " + std::string(what) +
                           " away from where the object model does; with obstacles give card_pose");
    }
  }
  scene_ = std::move(m);
  return *scene_;
}

}  // namespace tangle::planner
