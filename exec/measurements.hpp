#pragma once
// What playback measures (servo tracking per joint and group, penetration by body category, the
// ring against the plan's ring at every sample) and the verdict drawn from it.
#include <mujoco/mujoco.h>

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "exec/constraints.hpp"
#include "exec/scene.hpp"
#include "exec/servos.hpp"
#include "plan/plan.hpp"
#include "sim/pose.hpp"

namespace tangle::exec {

struct GroupTracking {
  std::string group;        // right_arm, left_arm, right_gripper, left_gripper
  double maxError = 0;      // rad
  double rmsError = 0;      // rad, over steps and joints of the group
  std::string worstJoint;
  double worstTime = 0;
};

// One hold: from a gripper's grasp event to its release (or the end of the run).
struct HoldRecord {
  std::string arm;
  int grasp = -1;
  double tGrasp = 0;         // s, the grasp event
  double gripSeconds = 0;    // s the plan clock waited for the grip (friction; 0 for a weld)
  bool gripStood = true;     // friction: the grip stood within the wait
  double tRelease = -1;      // s; -1: still held at the end
  // The largest slip physics caused: the ring's pose in the tool frame against that pose when
  // the grip stood (after a disturbance's slip: against where the slip put it).
  double maxSlip = 0, maxSlipAngle = 0;  // m, rad
  // The slip disturbances imposed in this hold (summed): the ring's pose in the tool frame
  // just after against just before.
  double imposedSlip = 0, imposedSlipAngle = 0;  // m, rad
  double imposedGripDepth = 0;  // m, deepest holding-hand/ring contact in the relax time after
                                // an imposed slip (VerdictLimits::imposedRelax; not in gripDepth)
  double gripDepth = 0;      // m, deepest holding-hand/ring contact in the hold
};

// The ring's support at the start (before the first grasp) or at the end: what the plan says and
// what physics has it on.
struct SupportRecord {
  std::string planned;                  // "fixture" or "resting"
  std::vector<std::string> touching;    // categories the ring touches ("card", "world", "robot", ...)
  bool fixture = false;                 // the fixture weld held it
};

// The measured part of ExecutionResult (exec/executor.hpp).
struct Measured {
  double maxPenetration = 0;         // m (positive = overlap)
  double penetrationTime = 0;
  std::string penetrationPair;       // "ring_seg03 (ring) vs card_top (card)"
  std::vector<std::pair<std::string, double>> penetrationByCategory;  // "robot-ring" -> depth
  // The holding hands on the ring (their own contacts, bounded on their own): deepest, when, which.
  double gripPenetration = 0, gripPenetrationTime = 0;
  std::string gripPenetrationPair;
  std::vector<HoldRecord> holds;
  std::vector<std::string> graspFailures;  // "grasp without contact: ...", "grip did not stand ..."
  std::vector<GroupTracking> tracking;
  std::vector<std::pair<std::string, double>> jointMaxError;  // per plan joint
  double ringDeviation = 0, ringDeviationAngle = 0;
  int ringDeviationSample = -1, ringDeviationAngleSample = -1;
};

// The verdict's thresholds (ExecOptions).
struct VerdictLimits {
  double maxFinalPosition = 0.005;        // m, final ring pose vs goal_ring
  double maxFinalAngle = 0.05;            // rad (a resting goal: its tilt, the turn off the ring's own axis)
  // rad, a resting goal's twist (the turn about the ring's own axis). Physics leaves it free: a
  // ring rests wherever friction stops it about its axis (CenterHook's settled goal placed at
  // twists of +-0.05 .. +-1 rad rests there, turning at most 0.035 rad; docs/physics.md), so
  // how the hand let go sets it, not the support. The bound keeps the gap within 0.2 x the
  // ring's radius of where the goal has it.
  double maxRestTwist = 0.2;
  double maxPenetration = 0.001;          // m
  double maxRingDeviation = 0.01;         // m, ring vs the plan's ring at every sample time
  double maxRingDeviationAngle = 0.1;     // rad
  double maxGripPenetration = 0.0005;     // m, holding hand on the ring (pads 0.04-0.07 mm deep)
  // s after an imposed slip in which the pads' depth is the slip's, not physics': the slip puts
  // the tube where it slid to, and flat pads that now span a joint of the capsule chain sit up to
  // 1.3 mm deep until the fingers yield (below 0.5 mm within 6 ms; docs/physics.md).
  double imposedRelax = 0.02;
  double maxSlip = 0.002;                 // m, slip physics causes in a hold (issue 13's target;
  double maxSlipAngle = 0.02;             // rad  measured at most 0.57 mm / 0.004 rad)
  double maxFinalSpeed = 0.001;           // m/s, the ring at the end (after the settle)
};

class Measurements {
 public:
  explicit Measurements(size_t servoCount) : jointMax_(servoCount, 0.0), jointMaxTime_(servoCount, 0.0) {}

  // After mj_step1 at t: the servos' errors against their reference, and every contact deeper
  // than zero that the ring's constraints do not own.
  void step(double t, const mjModel* m, const mjData* d, const Servos& servos, const ExecScene& scene,
            const RingConstraints& constraints, plan::Holder holder);
  // A hold begins (the grip stood; kinematics current) / ends at t.
  void holdStarted(plan::Arm a, int grasp, double tGrasp, double gripSeconds, bool stood, const mjData* d,
                   const ExecScene& scene);
  void holdEnded(plan::Arm a, double t);
  // A disturbance moved the ring on purpose: what it moved in each hold is the hold's imposed
  // slip, and the held ring's references start again from here.
  // For `imposedRelax` s after an imposed slip the holding pads' depth is the hold's
  // imposedGripDepth, not grip penetration.
  void rebaseHolds(const mjData* d, const ExecScene& scene, double imposedRelax);
  void graspFailed(std::string why) { m_.graspFailures.push_back(std::move(why)); }
  // The ring (world, now) against plan sample `index`.
  void ringAtSample(const sim::Pose& ring, const plan::Sample& s, int index);

  // Everything measured, per joint and group named by the plan's joints.
  Measured finish(const Servos& servos, const plan::Plan& p) const;

 private:
  void slip(const mjData* d, const ExecScene& scene);

  std::vector<double> jointMax_, jointMaxTime_;
  double groupSq_[4] = {0, 0, 0, 0};
  long groupN_[4] = {0, 0, 0, 0};
  std::map<std::pair<int, int>, double> byCategory_;
  std::array<int, 2> openHold_{-1, -1};        // per arm: index into m_.holds, -1 none
  std::array<sim::Pose, 2> holdRef_{};         // per arm: the ring in the tool frame when it stood
  std::array<double, 2> imposedUntil_{-1, -1}; // per arm: the relax time after an imposed slip ends
  Measured m_;
};

// The ring's pose in arm a's tool frame (kinematics current).
sim::Pose ringInTool(const mjData* d, const ExecScene& scene, plan::Arm a);
// What the ring touches now (categories of the other bodies, sorted, once each).
std::vector<std::string> ringTouches(const mjModel* m, const mjData* d, const ExecScene& scene);

// The ring at the end against the goal.
struct FinalRingError {
  double position = 0, angle = 0;  // m, rad
  sim::TiltTwist split;            // angle split about the ring's own axis
  bool resting = false;            // a resting goal: tilt and twist are bounded apart
  double speed = 0;                // m/s
};

// The verdict's reasons (empty: passed) from the final ring error, the measurements and the
// final state of d.
std::vector<std::string> verdict(const Measured& m, const FinalRingError& final, const VerdictLimits& limits,
                                 const mjModel* model, const mjData* d);

}  // namespace tangle::exec
