#pragma once
// Physics playback of a plan (sim/plan.hpp) with mj_step, and its verdict (DIR/execution.json).
//
// What the executor does, per 2 ms physics step at time t:
//  - Tracking: the 14 arm position servos get ctrl = q_plan(t) (linear interpolation between
//    samples) plus a velocity feed-forward (kv/kp)·q̇_plan(t), so that the servo law
//    kp·(ctrl − q) − kv·q̇ becomes kp·(q_plan − q) + kv·(q̇_plan − q̇): without it a PD servo with
//    damping on q̇ alone lags a moving reference by kv·q̇/kp. Each gripper servo gets the plan's
//    <s>_gripper_l_finger_joint value (the other finger joints follow by the model's couplings).
//    The gains are the model's (models/pr2/README.md); nothing is retuned here.
//  - Gravity compensation: the PR2 arms are spring-counterbalanced, the model is not, so after
//    mj_step1 (which computes qfrc_bias at the current state) qfrc_applied = qfrc_bias on the
//    arm dofs (gravity + Coriolis/centrifugal), then mj_step2. Finger dofs are not compensated.
//  - Grasps: at a grasp event the weld `grasp_<arm>` (palm–ring) is switched on at the CURRENT
//    relative pose (eq_data written from xpos/xquat); at a release it is switched off. The
//    ring's support at the start/goal: "fixture" = weld `ring_fixture` (ring–world) on at the
//    ring's current pose while no gripper holds it, "resting" = contact only.
//    MuJoCo 2.2 switches equalities with m->eq_active (model, not data). The executor loads its
//    own mjModel from the scene file, so toggling eq_active / writing eq_data there is safe.
//  - Gravity is on (the model's option), nothing else in the model is changed.
#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/plan.hpp"
#include "sim/pose.hpp"

namespace tangle::sim {

// What a frame consumer gets: the state, and the text an overlay needs.
struct FrameInfo {
  const mjModel* m = nullptr;
  const mjData* d = nullptr;
  std::string problem;
  double time = 0;          // simulated seconds
  double duration = 0;      // simulated seconds of the whole run (plan + settle)
  std::string phase;        // phase of the plan sample being played
  Holder holder = Holder::None;
  int graspCount = 0;       // grasp events so far
  int frameIndex = 0;
  int frameCount = 0;       // frames the whole run will produce
};

// Receives frames at ExecOptions::frameRate of simulated time (rendering lives in render/).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void frame(const FrameInfo& info) = 0;
  virtual void finish() {}  // after the last frame
};

// Called every physics step after mj_step1 and the executor's own ctrl/qfrc_applied, before
// mj_step2; it may modify d (push the ring, add qfrc_applied, ...). The executor rewrites
// qfrc_applied only on the arm dofs each step; anything else written there persists (MuJoCo
// never clears it), xfrc_applied likewise.
using Disturbance = std::function<void(const mjModel* m, mjData* d, double t)>;

// A push applied once at time t (tangle solve --disturb "t=T,target=ring|card,dx=..,dy=..,dz=.."
// or "...,target=ring,slip=S"). A push is physical: it moves the object along the straight line
// of the offset and stops where the object would come closer than ExecOptions::
// disturbanceClearance to anything it was not already that close to (the card blocks a threaded
// ring; a ring blocks the card). What was applied is recorded (AppliedDisturbance).
//  - ring held by one gripper: a slip. The pads let the tube slide through them and hold it
//    otherwise, so the ring turns about its own axis until the tube has slid `slip` metres
//    through the hand (signed, + = counter-clockwise about the ring's z); an offset dx/dy/dz
//    is projected onto the tube's direction at the grasp. That gripper's weld is re-anchored.
//  - ring on its fixture (nobody holds it): the fixture weld is re-anchored at the moved pose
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
};
// "t=4.5,target=ring,dx=0.01" or "frac=0.4,target=card,dy=-0.01"; throws InputError.
DisturbanceSpec parseDisturbance(const std::string& text);

// What a replanner gets when the executor abandons the plan.
struct ExecState {
  double t = 0;                    // plan time (s)
  std::string reason;
  std::vector<double> qpos;        // full qpos (m->nq)
  Holder holder = Holder::None;
  Arm primary = Arm::Right;        // the arm that grasped last (the keeper during a hand-off)
  int grasp[2] = {-1, -1};         // grasp id held by the right / left gripper
  Pose ring, card;                 // world, now
  Pose goalRing;                   // the plan's goal, moved with the card
};
// Returns a plan that starts at the state (its samples from t = 0), or nullopt with `failure` set.
using Replanner = std::function<std::optional<Plan>(const ExecState& state, std::string& failure)>;

struct ReplanRecord {
  double t = 0;            // plan time of the replan
  std::string reason;
  double seconds = 0;      // wall time of the replanner
  bool success = false;
  std::string failure;
};

struct ExecOptions {
  double frameRate = 30;          // frames per simulated second for the FrameSink
  double settleTime = 0.5;        // physics seconds after the last sample before measuring
  bool gravityCompensation = true;
  bool velocityFeedforward = true;
  // Verdict thresholds.
  double maxFinalPosition = 0.005;        // m, final ring pose vs goal_ring
  double maxFinalAngle = 0.05;            // rad
  double maxPenetration = 0.001;          // m
  double maxRingDeviation = 0.01;         // m, ring vs the plan's ring at every sample time
  double maxRingDeviationAngle = 0.1;     // rad
  Disturbance disturbance;
  // Disturbances and replanning. Without a replanner a disturbance is applied and the plan
  // followed on (the verdict shows what it did).
  std::vector<DisturbanceSpec> disturbances;
  Replanner replanner;
  // m: the ring this far from the plan's ring at a sample -> replan (undisturbed runs stay
  // within ~2.9 mm: servo tracking and the soft grasp welds)
  double replanPosition = 0.004;
  double replanAngle = 0.05;       // rad
  // Between noticing and replanning the servos hold still and the ring settles: at least
  // replanSettle s, then until the ring moves slower than settledSpeed / settledSpin, at most
  // replanSettleMax s.
  double replanSettle = 0.05;
  double replanSettleMax = 0.5;
  double settledSpeed = 0.005;     // m/s
  double settledSpin = 0.05;       // rad/s
  // m: a push stops this close to what it was not already touching; a little above the level-1
  // planning clearance (0.5 mm), so that the replanner can start from where it left the ring.
  double disturbanceClearance = 0.0006;
  int maxReplans = 3;
};

struct GroupTracking {
  std::string group;        // right_arm, left_arm, right_gripper, left_gripper
  double maxError = 0;      // rad
  double rmsError = 0;      // rad, over steps and joints of the group
  std::string worstJoint;
  double worstTime = 0;
};

struct ExecutionResult {
  bool passed = false;
  std::vector<std::string> reasons;  // empty when passed
  std::string plan, model, problem;

  Pose finalRing, goalRing;
  double finalPositionError = 0, finalAngleError = 0;

  double maxPenetration = 0;         // m (positive = overlap)
  double penetrationTime = 0;
  std::string penetrationPair;       // "ring_seg03 (ring) vs card_top (card)"
  std::vector<std::pair<std::string, double>> penetrationByCategory;  // "robot-ring" -> depth

  std::vector<GroupTracking> tracking;
  std::vector<std::pair<std::string, double>> jointMaxError;  // per plan joint

  double ringDeviation = 0, ringDeviationAngle = 0;
  int ringDeviationSample = -1, ringDeviationAngleSample = -1;

  int samples = 0, events = 0, grasps = 0, releases = 0, frames = 0;
  long steps = 0;
  double timestep = 0, simTime = 0, wallTime = 0;
  ExecOptions options;
  std::vector<ReplanRecord> replans;
  std::vector<AppliedDisturbance> disturbancesApplied;
  Plan executed;                                 // the plan as played (spliced after replans)

  nlohmann::json toJson() const;
};

// Plays `plan` on the model in `sceneXml`. Throws InputError when the plan does not fit the
// model (a joint, actuator or weld missing). The verdict is in the result, not an exception.
ExecutionResult execute(const Plan& plan, const std::string& sceneXml, const ExecOptions& options = {},
                        FrameSink* sink = nullptr);

// Writes eq_data of weld `eq` so that the weld holds body1 and body2 at their current relative
// pose (d->xpos / d->xquat must be up to date), and activates it. MuJoCo 2.2 layout: [0..2]
// anchor in body2's frame, [3..5] the same point in body1's frame, [6..9] the orientation of
// body2 in body1's frame (q1⁻¹·q2), [10] torquescale (kept). The anchor is the origin of body2
// (body1 if body2 is the world), i.e. the ring's centre for all three scene welds.
void weldAtCurrentPose(mjModel* m, const mjData* d, int eq);

}  // namespace tangle::sim
