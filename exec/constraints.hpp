#pragma once
// Grasp and support constraints: how the physics holds the ring while a gripper grasps it, and
// while its support (fixture, or resting) carries it. The executor decides WHEN (plan events,
// disturbances); a RingConstraints decides HOW: FrictionConstraints (the fingers hold it by
// contact) or WeldConstraints (a MuJoCo weld, once the pads touch the tube).
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>

#include "exec/scene.hpp"
#include "plan/vocabulary.hpp"
#include "sim/pose.hpp"
#include "sim/world.hpp"

namespace tangle::exec {

// How a gripper holds the ring: by contact friction (the fingers shut with their force-limited
// actuators; docs/physics.md), or by a weld made where the gripper has the ring, once both pads
// touch the tube (the comparison mode).
enum class GraspMode { Friction, Weld };
std::string graspModeName(GraspMode g);
// "friction" / "weld"; anything else is InputError(where, field, ...).
GraspMode parseGraspMode(const std::string& word, const std::string& where, const std::string& field);

// The grip's tuning, named once (docs/physics.md says how they were measured).
struct GripOptions {
  double padTolerance = 0.002;   // m: a weld needs both pads at most this far from the tube
  double shutCommand = 0.0;      // rad: the gripper servo's command while holding (shut; the force
                                 // limit sets the squeeze, ~33 N per pad on the 12 mm tube)
  double shutRamp = 0.1;         // s: the command goes from the plan's finger value to shut in this
                                 // long (a step slams the pads 0.7 mm into the tube)
  double stillSpeed = 0.01;      // rad/s: the driven finger joint is still below this...
  double stillFor = 0.02;        // s: ...for this long, with both pads on the tube: the grip stands
  double maxWait = 0.5;          // s: the longest the plan clock waits for a grip
};

class RingConstraints {
 public:
  virtual ~RingConstraints() = default;
  virtual GraspMode mode() const = 0;
  // Before the first step (kinematics current): the ring on its start support.
  virtual void start(const mjData* d, plan::Support startSupport) = 0;
  // Arm `a` closes on the ring (kinematics current). Returns "" or why the grasp does not hold
  // (weld: a pad off the tube), which fails the verdict.
  virtual std::string grasp(const mjData* d, plan::Arm a) = 0;
  // Friction: the plan clock waits after a grasp until gripStands (contacts current) has held
  // GripOptions::stillFor, then gripStood lets the support go.
  virtual bool awaitsGrip() const { return false; }
  virtual bool gripStands(const mjModel*, const mjData*, plan::Arm) const { return true; }
  virtual void gripStood(const mjData*, plan::Arm) {}
  // After the servos' commands, every step: the holding grippers' commands (friction: shut).
  virtual void command(mjData*) const {}
  // Arm `a` opens. `toSupport`: the last release of the plan, after which the goal support takes
  // the ring.
  virtual void release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) = 0;
  // A disturbance put the ring at `ring` (world) while `holder` held it (None: on its support;
  // held: d's ring is already there, kinematics current); the constraint now holds it there.
  // Returns "" or why the hold is lost (weld: a pad no longer on the tube), which fails the verdict.
  virtual std::string ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) = 0;
  // Whether a contact between two bodies is the grip's own (the holding gripper on the ring):
  // measured as the grip's penetration, bounded on its own.
  bool contactAllowed(int body1, int body2, plan::Holder holder) const;

 protected:
  // Finds the fixture weld `ring_fixture` (throws InputError(where, ...) when it is missing or
  // not a weld) and switches it off.
  RingConstraints(mjModel* m, const ExecScene& scene, const std::string& where);
  void fixtureAtStart(const mjData* d, plan::Support startSupport);
  void fixtureAtGoal(const mjData* d, bool toSupport, plan::Support goalSupport);
  void fixtureOff() { m_->eq_active[fixture_] = 0; }
  void fixtureAt(const sim::Pose& ring);

  mjModel* m_;
  const ExecScene& scene_;
  int fixture_ = -1;
};

// The pads of arm `a` against the ring: per pad the smallest signed distance to any ring geom (m,
// negative: overlap), +inf beyond `reach`. Runs collision on `scratch` with the pads' margins
// raised to `reach` for the call (m is restored).
std::array<double, 2> padDistances(mjModel* m, const mjData* d, mjData* scratch, const ExecScene& scene, plan::Arm a,
                                   double reach);
// Both pads of arm `a` in contact with the ring in d's current contacts.
bool padsOnRing(const mjModel* m, const mjData* d, const ExecScene& scene, plan::Arm a);

// Welds `grasp_right`, `grasp_left` (palm-ring) and `ring_fixture` (ring-world), switched with
// m->eq_active (MuJoCo 2.2: model, not data) and anchored at the pose of the moment: a grasp
// holds the ring where the gripper has it, if both pads touch the tube within the tolerance.
// "resting" is contact only. The executor's model is its own copy, so writing eq_data /
// eq_active there is safe.
class WeldConstraints : public RingConstraints {
 public:
  // Throws InputError(where, ...) when a weld is missing or is not a weld, or the pads are missing.
  WeldConstraints(mjModel* m, const ExecScene& scene, const std::string& where, GripOptions o = {});

  GraspMode mode() const override { return GraspMode::Weld; }
  void start(const mjData* d, plan::Support startSupport) override;
  std::string grasp(const mjData* d, plan::Arm a) override;
  void release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) override;
  std::string ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) override;

 private:
  GripOptions o_;
  sim::DataPtr scratch_;
  std::array<int, 2> grasp_{};  // per arm (plan::index)
  std::array<bool, 2> welded_{};
};

// No grasp weld: at a grasp event the gripper is commanded shut (GripOptions::shutCommand) and
// the fixture holds the ring until the grip stands; at a release the gripper follows the plan's
// finger values again (they open). Supports as WeldConstraints.
class FrictionConstraints : public RingConstraints {
 public:
  // Throws InputError(where, ...) when the fixture weld, the pads or a gripper actuator is missing.
  FrictionConstraints(mjModel* m, const ExecScene& scene, const std::string& where, GripOptions o = {});

  GraspMode mode() const override { return GraspMode::Friction; }
  void start(const mjData* d, plan::Support startSupport) override;
  std::string grasp(const mjData* d, plan::Arm a) override;
  bool awaitsGrip() const override { return true; }
  bool gripStands(const mjModel* m, const mjData* d, plan::Arm a) const override;
  void gripStood(const mjData* d, plan::Arm a) override;
  void command(mjData* d) const override;
  void release(const mjData* d, plan::Arm a, bool toSupport, plan::Support goalSupport) override;
  std::string ringMoved(const mjData* d, plan::Holder holder, const sim::Pose& ring) override;

 private:
  GripOptions o_;
  std::array<bool, 2> shut_{};      // per arm: commanded shut
  std::array<double, 2> shutAt_{};  // per arm: when the shut command began
};

// Writes eq_data of weld `eq` so that the weld holds body1 and body2 at their current relative
// pose (d->xpos / d->xquat must be up to date), and activates it. MuJoCo 2.2 layout: [0..2]
// anchor in body2's frame, [3..5] the same point in body1's frame, [6..9] the orientation of
// body2 in body1's frame (q1⁻¹·q2), [10] torquescale (kept). The anchor is the origin of body2
// (body1 if body2 is the world), i.e. the ring's centre for all three scene welds.
void weldAtCurrentPose(mjModel* m, const mjData* d, int eq);

}  // namespace tangle::exec
