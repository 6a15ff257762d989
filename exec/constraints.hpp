#pragma once
// Grasp and support constraints: how the physics holds the ring while a gripper grasps it, and
// while its support (fixture, or resting) carries it. The executor decides WHEN (plan events,
// disturbances); a RingConstraints decides HOW. Today's one is WeldConstraints (MuJoCo welds);
// friction grasps and real supports are other implementations of the same interface.
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>

#include "exec/scene.hpp"
#include "plan/vocabulary.hpp"
#include "sim/pose.hpp"

namespace tangle::exec {

class RingConstraints {
 public:
  virtual ~RingConstraints() = default;
  // Before the first step (kinematics current): the ring on its start support.
  virtual void start(const mjData* d, plan::Support startSupport) = 0;
  // Arm `a` closes on the ring / opens (kinematics current). `toSupport`: the last release of
  // the plan, after which the goal support takes the ring.
  virtual void grasp(const mjData* d, plan::Arm a) = 0;
  virtual void release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) = 0;
  // A disturbance put the ring at `ring` (world) while `holder` held it (None: on its support);
  // the constraint now holds it there.
  virtual void ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) = 0;
  // Whether a contact between two bodies is the constraint's own (the holding gripper on the
  // ring) rather than a penetration to report.
  virtual bool contactAllowed(int body1, int body2, plan::Holder holder) const = 0;
};

// Welds `grasp_right`, `grasp_left` (palm-ring) and `ring_fixture` (ring-world), switched with
// m->eq_active (MuJoCo 2.2: model, not data) and anchored at the pose of the moment: a grasp
// holds the ring where the gripper has it. "resting" is contact only. The executor's model is
// its own copy, so writing eq_data / eq_active there is safe.
class WeldConstraints : public RingConstraints {
 public:
  // Throws InputError(where, ...) when a weld is missing or is not a weld.
  WeldConstraints(mjModel* m, const ExecScene& scene, const std::string& where);

  void start(const mjData* d, plan::Support startSupport) override;
  void grasp(const mjData* d, plan::Arm a) override;
  void release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) override;
  void ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) override;
  bool contactAllowed(int body1, int body2, plan::Holder holder) const override;

 private:
  mjModel* m_;
  const ExecScene& scene_;
  std::array<int, 2> grasp_{};  // per arm (plan::index)
  int fixture_ = -1;
};

// Writes eq_data of weld `eq` so that the weld holds body1 and body2 at their current relative
// pose (d->xpos / d->xquat must be up to date), and activates it. MuJoCo 2.2 layout: [0..2]
// anchor in body2's frame, [3..5] the same point in body1's frame, [6..9] the orientation of
// body2 in body1's frame (q1⁻¹·q2), [10] torquescale (kept). The anchor is the origin of body2
// (body1 if body2 is the world), i.e. the ring's centre for all three scene welds.
void weldAtCurrentPose(mjModel* m, const mjData* d, int eq);

}  // namespace tangle::exec
