#include "planner/scene_models.hpp"

#include <cstdio>
#include <stdexcept>

#include "sim/error.hpp"
#include "sim/puzzle.hpp"

namespace tangle::planner {

sim::ModelPtr SceneModels::compile(const std::string& file, const std::string& extras) {
  ++compiles_;
  if (s_.obstacles.empty() && extras.empty()) return sim::loadModel(file);
  return sim::loadModelWithExtras(file, (s_.obstacles.empty() ? "" : obstacleXml(s_, obstacleCard())) + extras, s_.path);
}

const sim::Pose& SceneModels::obstacleCard() {
  if (!obstacleCard_) {
    if (s_.hasCardPose) {
      obstacleCard_ = s_.cardPose;
    } else {  // read from the object model as it places the card (without obstacles: they need it)
      ++compiles_;
      const sim::ModelPtr plain = sim::loadModel(s_.objectModel);
      obstacleCard_ = sim::Puzzle::find(plain.get(), s_.objectModel).cardPose(plain.get());
    }
  }
  return *obstacleCard_;
}

sim::ModelPtr SceneModels::takeObject() {
  if (objectTaken_) throw std::logic_error("SceneModels: the object model is handed over once");
  objectTaken_ = true;
  return compile(s_.objectModel, objectExtras_);
}

sim::ModelPtr SceneModels::takeScene() {
  if (sceneTaken_) throw std::logic_error("SceneModels: the scene is handed over once");
  sceneTaken_ = true;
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
  return m;
}

}  // namespace tangle::planner
