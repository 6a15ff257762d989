#pragma once
// What a solve builds before it searches, built once and shared with the replans of its plan:
// the scenario's models (compiled once, planner/scene_models.hpp), the roadmap (read once), and
// the level-1 and level-2 worlds for the card where it is (a replan's retries share them; a
// moved card gets new worlds on copies of the first worlds' models, not new compiles).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/manipulation/supports.hpp"
#include "planner/world/manip_world.hpp"
#include "planner/object/ring_world.hpp"
#include "planner/object/roadmap.hpp"
#include "planner/scene_models.hpp"

namespace tangle::planner {

class SolveContext {
 public:
  explicit SolveContext(Scenario s) : models_(std::move(s)) {}

  const Scenario& scenario() const { return models_.scenario(); }
  const SceneModels& models() const { return models_; }
  // A resting goal's free pose (card frame): the goal of this solve's replans.
  void setRingGoal(const sim::Pose& inCard) { models_.setRingGoal(inCard); }
  // A resting start's settle and free pose: a replan from a ring still on its support (during
  // the lift) lifts it to the same free pose under the same rule (solveFromState).
  void setRestingStart(const RestingEnd& e) { restingStart_ = e; }
  const std::optional<RestingEnd>& restingStart() const { return restingStart_; }
  // A resting goal's approach (card frame, its far end, the replans' goal, .. the free pose): the
  // replans end with it too.
  void setGoalApproach(std::vector<sim::Pose> approach) { goalApproach_ = std::move(approach); }
  const std::vector<sim::Pose>& goalApproach() const { return goalApproach_; }
  // Static scene bodies for level 1's world only; before the first ringWorld call.
  void addObjectExtras(const std::string& worldbodyXml) { models_.addObjectExtras(worldbodyXml); }

  // Level 1's world with the card at `card` (world; null: where the scenario puts it).
  std::shared_ptr<const RingWorld> ringWorld(const sim::Pose* card);
  // The scenario's roadmap. Queries only read it, so a solve and its replans share one.
  std::shared_ptr<Roadmap> roadmap();
  // Level 2's world likewise. `savedXml`: write the compiled model there (the first solve's
  // DIR/scene.xml; it must be made before anything else is compiled, so only on first use).
  std::shared_ptr<const ManipWorld> manipWorld(const sim::Pose* card, const std::string& savedXml = "");

 private:
  // The worlds of one level: the first, made on the compiled model itself with the scenario's
  // card placement, whose model later worlds copy, and the one for the card's latest placement
  // (nullopt: the model's own), rebuilt when the card moves.
  template <class W>
  struct Worlds {
    std::shared_ptr<const W> first, current;
    std::optional<sim::Pose> card;
    bool fits(const std::optional<sim::Pose>& c) const;
  };

  SceneModels models_;
  std::shared_ptr<Roadmap> roadmap_;
  Worlds<RingWorld> ring_;
  Worlds<ManipWorld> manip_;
  std::optional<RestingEnd> restingStart_;
  std::vector<sim::Pose> goalApproach_;
};

}  // namespace tangle::planner
