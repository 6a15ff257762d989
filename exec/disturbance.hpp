#pragma once
// Disturbances: seeded pushes of the ring or the card during playback (docs/robustness.md).
#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

#include "exec/constraints.hpp"
#include "exec/scene.hpp"
#include "exec/servos.hpp"
#include "plan/plan.hpp"

namespace tangle::exec {

// A push applied once at time t (tangle solve --disturb "t=T,target=ring|card,dx=..,dy=..,dz=.."
// or "...,target=ring,slip=S"). A push is physical: it moves the object along the straight line
// of the offset and stops where the object would come closer than ExecOptions::
// disturbanceClearance to anything it was not already that close to (the card blocks a threaded
// ring; a ring blocks the card). What was applied is recorded (AppliedDisturbance).
//  - ring held by one gripper: a slip. The pads let the tube slide through them and hold it
//    otherwise, so the ring turns about its own axis until the tube has slid `slip` metres
//    through the hand (signed, + = counter-clockwise about the ring's z); an offset dx/dy/dz
//    is projected onto the tube's direction at the grasp. The ring is put there (its pose in
//    the tool frame is now off the plan's grasp: the executor sees the deviation and replans)
//    and the grip stays shut on it (a weld is made again there if both pads still touch).
//  - ring on its fixture (nobody holds it): the fixture is re-anchored at the moved pose
//    (moved by the offset, or turned about its axis by slip / R).
//  - ring during a hand-off (both hold): the push waits until one gripper holds.
//  - card: the card body (static; the stand is its child) is moved by `offset` in the model
//    (m->body_pos): the world changed, and so did the goal, which is fixed to the card.
struct DisturbanceSpec {
  enum class Target { Ring, Card };
  double t = 0;              // s of plan time; < 0: use `fraction` of the plan's duration
  double fraction = -1;
  Target target = Target::Ring;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool bySlip = false;       // ring only: `slip` given instead of an offset
  double slip = 0;           // m along the tube
};
// What a disturbance did when it was applied.
struct AppliedDisturbance {
  double t = 0;
  std::string target;        // "ring" or "card"
  std::string kind;          // "slip" (ring held), "push" (ring on its fixture, or the card)
  double asked = 0;          // m: |offset|, or |slip| (after projection onto the tube)
  double applied = 0;        // m: how far it moved before contact stopped it
  std::string stoppedBy;     // the contact that stopped it ("" if it went the whole way)
  std::string text;          // "t=4.500 ring slip 10.0 of 10.0 mm"
  std::string failure;       // "" or why the hold was lost (RingConstraints::ringMoved)
};
// "t=4.5,target=ring,dx=0.01" or "frac=0.4,target=card,dy=-0.01"; throws InputError.
DisturbanceSpec parseDisturbance(const std::string& text);

// The run's disturbances in time order, applied when due.
class Disturbances {
 public:
  // `clearance`: ExecOptions::disturbanceClearance. Fractions are of `planDuration`.
  Disturbances(const std::vector<DisturbanceSpec>& specs, double planDuration, double clearance);

  // What a push acts on, at time t.
  struct World {
    mjModel* m;
    mjData* d;
    const ExecScene& scene;
    RingConstraints& constraints;
    const Servos& servos;
  };
  // Applies the disturbances due at t (a ring push waits while both grippers hold). A card push
  // moves the plan's goal with the card and calls askReplan(why) with what it did to the plan's
  // upcoming samples from `nextSample`. A moved ring is left to the replanner's ring check.
  void applyDue(double t, const World& w, plan::Holder holder, plan::Plan& plan, size_t nextSample,
                const std::function<void(std::string)>& askReplan);
  const std::vector<AppliedDisturbance>& applied() const { return applied_; }

 private:
  struct Pending {
    DisturbanceSpec spec;
    double t;
  };
  AppliedDisturbance pushRing(double t, const World& w, const DisturbanceSpec& ds, plan::Holder holder) const;
  AppliedDisturbance pushCard(double t, const World& w, const DisturbanceSpec& ds) const;
  // Why the plan cannot go on as it is after the card moved (its upcoming samples against it).
  std::string cardConsequence(const World& w, const AppliedDisturbance& ad, const plan::Plan& plan,
                              size_t nextSample) const;

  std::vector<Pending> pending_;
  size_t next_ = 0;
  double clearance_;
  std::vector<AppliedDisturbance> applied_;
};

}  // namespace tangle::exec
