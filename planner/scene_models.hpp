#pragma once
// A scenario's two MuJoCo models, each compiled at most once per solve: the object-only world
// (level 1) and the robot scene (level 2), both with the scenario's obstacles placed for ONE
// card pose, resolved once. Whoever moves the card (the scenario's card_pose, a replan after a
// push) does it in a copy: mj_copyModel takes a fraction of a compile.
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
  // Compiled on first use, then the same model. Errors are InputError naming the model file.
  const mjModel& object();
  // The scene: the last model MuJoCo parses until another compile (so mj_saveLastXML right
  // after this call saves it). With obstacles and no card_pose, the scene must place the card
  // where the object model does, or the two levels would see the obstacles in different places:
  // InputError(scenario, "card_pose", ...) otherwise.
  const mjModel& scene();
  // The card's world pose the obstacles were placed for: the scenario's card_pose, else the
  // object model's own placement.
  const sim::Pose& obstacleCard();
  // How many models this has compiled (at most one object and one scene model, plus the
  // object model without obstacles when the card pose had to be read from it).
  int compiles() const { return compiles_; }

 private:
  sim::ModelPtr compile(const std::string& file);

  Scenario s_;
  sim::ModelPtr object_, scene_;
  std::optional<sim::Pose> obstacleCard_;
  int compiles_ = 0;
};

}  // namespace tangle::planner
