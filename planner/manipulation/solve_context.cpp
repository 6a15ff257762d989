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
bool SolveContext::ForCard<W>::fits(const sim::Pose* c) const {
  return world && same(card, c ? std::optional<sim::Pose>(*c) : std::nullopt);
}

std::shared_ptr<const RingWorld> SolveContext::ringWorld(const sim::Pose* card) {
  const std::optional<sim::Pose> at = placement(scenario(), card);
  if (!ring_.fits(at ? &*at : nullptr)) {
    sim::ModelPtr copy = sim::copyModel(&models_.object());
    ring_ = {at, std::make_shared<RingWorld>(std::move(copy), scenario().objectModel, at ? &*at : nullptr)};
  }
  return ring_.world;
}

std::shared_ptr<Roadmap> SolveContext::roadmap() {
  if (!roadmap_) roadmap_ = std::make_shared<Roadmap>(Roadmap::load(scenario().roadmap));
  return roadmap_;
}

std::shared_ptr<const ManipWorld> SolveContext::manipWorld(const sim::Pose* card, const std::string& savedXml) {
  const std::optional<sim::Pose> at = placement(scenario(), card);
  if (manip_.fits(at ? &*at : nullptr) && savedXml.empty()) return manip_.world;
  const int before = models_.compiles();
  const mjModel& compiled = models_.scene();
  // mj_saveLastXML saves the last model MuJoCo parsed: only right after compiling the scene.
  if (!savedXml.empty() && models_.compiles() == before)
    throw std::logic_error("SolveContext: the scene can be saved only by the call that compiles it");
  manip_ = {at, std::make_shared<ManipWorld>(scenario(), sim::copyModel(&compiled), at ? &*at : nullptr, savedXml)};
  return manip_.world;
}

}  // namespace tangle::planner
