#include "planner/world/manip_world.hpp"

#include <algorithm>

#include "sim/error.hpp"

namespace tangle::planner {

ManipWorld::ManipWorld(const Scenario& s, sim::ModelPtr scene, const sim::Pose* cardPose, const std::string& savedXml)
    : model_(std::move(scene)) {
  puzzle_ = sim::Puzzle::find(model_.get(), s.sceneModel);
  if (!s.camera.empty() && mj_name2id(model_.get(), mjOBJ_CAMERA, s.camera.c_str()) < 0)
    throw InputError(s.path, "camera", "the scene has no camera named '" + s.camera + "'");
  // The card is a static child of the world: moving it is a change of its body pose.
  if (cardPose) cardPose->toMujoco(model_->body_pos + 3 * puzzle_.cardBody, model_->body_quat + 4 * puzzle_.cardBody);
  card_ = puzzle_.cardPose(model_.get());
  if (!savedXml.empty()) {
    char err[512] = "";
    if (!mj_saveLastXML(savedXml.c_str(), model_.get(), err, sizeof err))
      throw InputError(savedXml, "", std::string("cannot save the compiled model: ") + err);
  }
  robot_ = std::make_unique<Robot>(model_.get(), s.sceneModel);
  grasps_ = makeGraspSet(puzzle_.ring, graspSetFor(s));
  const int home = sim::requireId(model_.get(), mjOBJ_KEY, "home", s.sceneModel);
  home_.assign(model_->key_qpos + home * model_->nq, model_->key_qpos + (home + 1) * model_->nq);

  // The checkers copy the model they are given: hand them one without constraint rows. The
  // scene's njmax (1000, for physics) gives every mjData an 8 MB efc_AR that kinematics and
  // collision never touch, and making one cost ~55 ms of CPU (zeroing, page faults); a CenterHook
  // solve makes nine (checker pools, the search's scratch data).
  const sim::ModelPtr checkModel = sim::copyModel(model_.get());
  checkModel->njmax = kCheckerNjmax;
  follow_ = std::make_unique<sim::CollisionChecker>(checkModel.get(), sim::CheckerOptions{0.0, kFollowClearance});
  transit_ = std::make_unique<sim::CollisionChecker>(checkModel.get(), sim::CheckerOptions{0.0, kTransitClearance});
  contact_ = std::make_unique<sim::CollisionChecker>(checkModel.get(), sim::CheckerOptions{kFingerContactTolerance, 0.0});
  const std::vector<int> ring{puzzle_.ringBody};
  supportBodies_ = sim::subtreeBodies(model_.get(), puzzle_.cardBody);
  if (const int table = mj_name2id(model_.get(), mjOBJ_BODY, "table"); table >= 0)
    for (int b : sim::subtreeBodies(model_.get(), table)) supportBodies_.push_back(b);
  for (bool onSupport : {false, true})
    for (int h = 0; h < 4; ++h) {
      sim::ContactAllowance a(model_.get());
      if (h == 0 || h == 2) a.allow(robot_->arm(Arm::Right).gripperBodies, ring);
      if (h == 1 || h == 2) a.allow(robot_->arm(Arm::Left).gripperBodies, ring);
      if (onSupport) a.allow(supportBodies_, ring);
      (onSupport ? followOnSupportAllow_ : followAllow_).push_back(std::move(a));
    }
  {
    std::vector<int> notRing, notSupport;
    for (int b = 0; b < model_->nbody; ++b) {
      if (b != puzzle_.ringBody) notRing.push_back(b);
      if (std::find(supportBodies_.begin(), supportBodies_.end(), b) == supportBodies_.end()) notSupport.push_back(b);
    }
    supportOnly_ = std::make_unique<sim::ContactAllowance>(model_.get());
    supportOnly_->allow(notRing, notRing);
    supportOnly_->allow(ring, notSupport);
  }
  for (Arm side : {Arm::Right, Arm::Left}) {
    const auto& moving = robot_->arm(side).armBodies;
    std::vector<int> rest;
    for (int b = 0; b < model_->nbody; ++b)
      if (std::find(moving.begin(), moving.end(), b) == moving.end()) rest.push_back(b);
    for (bool touch : {false, true}) {
      sim::ContactAllowance a(model_.get());
      a.allow(rest, rest);
      if (touch) a.allow(robot_->arm(side).gripperBodies, ring);
      transitAllow_.push_back(std::move(a));
    }
  }
}

sim::CheckResult ManipWorld::checkFollow(const std::vector<double>& qpos, std::optional<Arm> holder, bool both,
                                         double supportDepth) const {
  const int h = both ? 2 : holder ? plan::index(*holder) : 3;
  if (supportDepth < 0) return follow_->check(qpos, &followAllow_[h]);
  const sim::CheckResult rest = follow_->check(qpos, &followOnSupportAllow_[h]);
  if (!rest.valid) return rest;
  // The ring on its support: contacts deeper than contact_'s tolerance are offending there; they
  // pass up to the segment's bound.
  sim::CheckResult onSupport = contact_->check(qpos, supportOnly_.get());
  if (onSupport.valid || onSupport.depth <= supportDepth) return rest;
  return onSupport;
}

sim::CheckResult ManipWorld::checkTransit(const std::vector<double>& qpos, Arm moving, bool touchRing, bool fine) const {
  return (fine ? follow_ : transit_)->check(qpos, &transitAllow_[2 * plan::index(moving) + (touchRing ? 1 : 0)]);
}

sim::CheckResult ManipWorld::checkFingers(const std::vector<double>& qpos, Arm moving) const {
  return contact_->check(qpos, &transitAllow_[2 * plan::index(moving) + 1]);
}

}  // namespace tangle::planner
