#include "planner/manipulation/solve_context.hpp"

#include <stdexcept>

namespace tangle::planner {
namespace {

// The card placement a world is asked for: `card`, else the scenario's card_pose, else none
// (the model's own).
std::optional<sim::Pose> placement(const Scenario& s, const sim::Pose* card) {
  if (card) return *card;
  if (s.hasCardPose) return s.cardPose;
  return std::nullopt;
}

bool same(const std::optional<sim::Pose>& a, const std::optional<sim::Pose>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->p == b->p && a->q.coeffs() == b->q.coeffs());
}

}  // namespace

template <class W>
bool SolveContext::Worlds<W>::fits(const std::optional<sim::Pose>& c) const {
  return current && same(card, c);
}

// A later world copies the first one's model. Its card pose is then the scenario's, not the
// compiled one, which only matters for a world asked for the model's own placement: that is the
// first world's own placement (the scenario has no card_pose), so its model still has it.
std::shared_ptr<const RingWorld> SolveContext::ringWorld(const sim::Pose* card) {
  const std::optional<sim::Pose> at = placement(scenario(), card);
  if (ring_.fits(at)) return ring_.current;
  sim::ModelPtr m = ring_.first ? sim::copyModel(ring_.first->model()) : models_.takeObject();
  ring_.current = std::make_shared<RingWorld>(std::move(m), scenario().objectModel, at ? &*at : nullptr);
  ring_.card = at;
  if (!ring_.first) ring_.first = ring_.current;
  return ring_.current;
}

std::shared_ptr<Roadmap> SolveContext::roadmap() {
  if (!roadmap_) roadmap_ = std::make_shared<Roadmap>(Roadmap::load(scenario().roadmap));
  return roadmap_;
}

std::shared_ptr<const ManipWorld> SolveContext::manipWorld(const sim::Pose* card, const std::string& savedXml) {
  const std::optional<sim::Pose> at = placement(scenario(), card);
  // mj_saveLastXML saves the last model MuJoCo parsed: only right after compiling the scene.
  if (!savedXml.empty() && manip_.first)
    throw std::logic_error("SolveContext: the scene can be saved only by the call that compiles it");
  if (manip_.fits(at)) return manip_.current;
  sim::ModelPtr m = manip_.first ? sim::copyModel(manip_.first->model()) : models_.takeScene();
  manip_.current = std::make_shared<ManipWorld>(scenario(), std::move(m), at ? &*at : nullptr, savedXml);
  manip_.card = at;
  if (!manip_.first) manip_.first = manip_.current;
  return manip_.current;
}

}  // namespace tangle::planner
