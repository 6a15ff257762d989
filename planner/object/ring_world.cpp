#include "planner/object/ring_world.hpp"

#include <cstdio>

namespace tangle::planner {

RingWorld::RingWorld(sim::ModelPtr model, const std::string& where, const sim::Pose* cardPose,
                     double clearance)
    : model_(std::move(model)), puzzle_(sim::Puzzle::find(model_.get(), where)), clearance_(clearance) {
  if (cardPose) {
    // The card is a static child of the world: moving it is a change of its body pose.
    cardPose->toMujoco(model_->body_pos + 3 * puzzle_.cardBody, model_->body_quat + 4 * puzzle_.cardBody);
  }
  card_ = puzzle_.cardPose(model_.get());
  qpos0_.assign(model_->qpos0, model_->qpos0 + model_->nq);
  checker_ = std::make_unique<sim::CollisionChecker>(model_.get(), sim::CheckerOptions{0.0, clearance_});
  char c[48];
  std::snprintf(c, sizeof c, "-clearance%.6g", clearance_);
  fingerprint_ = puzzle_.geometryFingerprint(model_.get()) + c;
  extraObstacles_ = puzzle_.hasOtherGeoms(model_.get());
}

sim::CheckResult RingWorld::check(const sim::Pose& inCard) const {
  ++checks_;
  const sim::Pose world = card_ * inCard;
  const int adr = puzzle_.ringQposAdr;
  return checker_->check([&](mjData* d) {
    mju_copy(d->qpos, qpos0_.data(), model_->nq);
    world.toMujoco(d->qpos + adr, d->qpos + adr + 3);
  });
}

bool RingWorld::isValid(const sim::Pose& inCard) const { return check(inCard).valid; }

}  // namespace tangle::planner
