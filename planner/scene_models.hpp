#pragma once
// A scenario's two MuJoCo models, each compiled at most once per solve: the object-only world
// (level 1) and the robot scene (level 2), both with the scenario's obstacles placed for ONE
// card pose, resolved once. Each is handed over once, to the first world made on it; worlds for
// another card pose (a replan after a push) copy that world's model (mj_copyModel: the scene's
// 5.6 MB in ~50 ms, against ~330 ms to compile it) and move the card in the copy.
#include <mujoco/mujoco.h>

#include <optional>

#include "planner/scenario.hpp"
#include "sim/pose.hpp"
#include "sim/world.hpp"

namespace tangle::planner {

class SceneModels {
 public:
  explicit SceneModels(Scenario s) : s_(std::move(s)) {}

  const Scenario& scenario() const { return s_; }
  // A resting goal: replans go to the free pose above where physics settled it.
  void setRingGoal(const sim::Pose& inCard) { s_.ringGoal = inCard; }
  // The compiled model, once (a second call is a logic_error). Errors are InputError naming the
  // model file.
  sim::ModelPtr takeObject();
  // MJCF world bodies added to the object model only (before takeObject): the scene's static
  // supports level 1 must see when a resting end needs them (docs/physics.md, "Supports").
  void addObjectExtras(const std::string& worldbodyXml) { objectExtras_ += worldbodyXml; }
  // The scene: the last model MuJoCo parses until another compile (so mj_saveLastXML right
  // after this call saves it). With obstacles and no card_pose, the scene must place the card
  // where the object model does, or the two levels would see the obstacles in different places:
  // InputError(scenario, "card_pose", ...) otherwise.
  sim::ModelPtr takeScene();
  // The card's world pose the obstacles were placed for: the scenario's card_pose, else the
  // object model's own placement.
  const sim::Pose& obstacleCard();
  // How many models this has compiled (at most one object and one scene model, plus the
  // object model without obstacles when the card pose had to be read from it).
  int compiles() const { return compiles_; }

 private:
  sim::ModelPtr compile(const std::string& file, const std::string& extras = "");

  Scenario s_;
  std::string objectExtras_;
  bool objectTaken_ = false, sceneTaken_ = false;
  std::optional<sim::Pose> obstacleCard_;
  int compiles_ = 0;
};

}  // namespace tangle::planner
