#include "planner/object/ring_world.hpp"

#include <algorithm>
#include <cmath>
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
  prepareFarTest();
  // One check now, so the checker's pool holds an mjData before the first query (making one
  // costs ~30 ms for this model's arena, which would otherwise land inside a query's time).
  checker_->check(std::span<const double>(qpos0_));
}

void RingWorld::prepareFarTest() {
  const mjModel* m = model_.get();
  farTest_ = true;
  for (int g = 0; g < m->ngeom; ++g) {
    const mjtNum* s = m->geom_size + 3 * g;
    const int body = m->geom_bodyid[g];
    const Eigen::Vector3d pos(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
    if (body == puzzle_.ringBody) {
      // Ring geoms in the body frame: capsules and cylinders by their end caps, others by rbound.
      double reach = pos.norm() + m->geom_rbound[g];
      if (m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_CYLINDER) {
        const Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2],
                                   m->geom_quat[4 * g + 3]);
        const Eigen::Vector3d axis = q.normalized() * Eigen::Vector3d(0, 0, s[1]);
        reach = std::max((pos + axis).norm(), (pos - axis).norm()) + s[0];  // + the radius
      }
      ringBound_ = std::max(ringBound_, reach);
      continue;
    }
    // Everything else must be static (welded to the world, not mocap: e.g. not a body below the
    // ring), so its pose follows from the model alone.
    if (m->body_weldid[body] != 0 || m->body_mocapid[body] >= 0) {
      farTest_ = false;
      continue;
    }
    Box box;
    switch (m->geom_type[g]) {
      case mjGEOM_BOX:
      case mjGEOM_ELLIPSOID: box.halfExtents = Eigen::Vector3d(s[0], s[1], s[2]); break;
      case mjGEOM_SPHERE: box.halfExtents = Eigen::Vector3d::Constant(s[0]); break;
      case mjGEOM_CAPSULE: box.halfExtents = Eigen::Vector3d(s[0], s[0], s[1] + s[0]); break;
      case mjGEOM_CYLINDER: box.halfExtents = Eigen::Vector3d(s[0], s[0], s[1]); break;
      case mjGEOM_MESH:  // bounding sphere about the geom frame
        box.halfExtents = Eigen::Vector3d::Constant(m->geom_rbound[g]);
        break;
      default: farTest_ = false; continue;
    }
    sim::Pose world = sim::Pose::fromMujoco(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    for (int b = body; b != 0; b = m->body_parentid[b])
      world = sim::Pose::fromMujoco(m->body_pos + 3 * b, m->body_quat + 4 * b) * world;
    box.centre = world.p;
    box.rotation = world.q.toRotationMatrix();
    obstacles_.push_back(box);
  }
}

bool RingWorld::farFromEverything(const sim::Pose& ring) const {
  const double need = ringBound_ + clearance_ + kFarBand;
  for (const Box& b : obstacles_) {
    const Eigen::Vector3d local = b.rotation.transpose() * (ring.p - b.centre);
    if ((local.cwiseAbs() - b.halfExtents).cwiseMax(0.0).squaredNorm() <= need * need) return false;
  }
  return true;
}

sim::CheckResult RingWorld::check(const sim::Pose& inCard) const {
  ++checks_;
  const sim::Pose world = card_ * inCard;
  if (farTest_ && farFromEverything(world)) {
    ++farChecks_;
    return {};
  }
  const int adr = puzzle_.ringQposAdr;
  return checker_->check([&](mjData* d) {
    mju_copy(d->qpos, qpos0_.data(), model_->nq);
    world.toMujoco(d->qpos + adr, d->qpos + adr + 3);
  });
}

bool RingWorld::isValid(const sim::Pose& inCard) const { return check(inCard).valid; }

}  // namespace tangle::planner
