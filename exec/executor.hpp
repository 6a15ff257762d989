#pragma once
// Physics playback of a plan (plan/plan.hpp) with mj_step, and its verdict (DIR/execution.json).
//
// What the executor does, per 2 ms physics step at time t (exec/executor.cpp is that loop; each
// part is a file of its own):
//  - Tracking (exec/servos): the 14 arm position servos get ctrl = q_plan(t) (linear
//    interpolation between samples) plus a velocity feed-forward (kv/kp)·q̇_plan(t), so that the
//    servo law kp·(ctrl − q) − kv·q̇ becomes kp·(q_plan − q) + kv·(q̇_plan − q̇): without it a PD
//    servo with damping on q̇ alone lags a moving reference by kv·q̇/kp. Each gripper servo gets
//    the plan's <s>_gripper_l_finger_joint value (the other finger joints follow by the model's
//    couplings). The gains are the model's (models/pr2/README.md); nothing is retuned here.
//  - Gravity compensation (exec/servos): the PR2 arms are spring-counterbalanced, the model is
//    not, so after mj_step1 (which computes qfrc_bias at the current state) qfrc_applied =
//    qfrc_bias on the arm dofs (gravity + Coriolis/centrifugal), then mj_step2. Finger dofs are
//    not compensated.
//  - Grasps and supports (exec/constraints): ExecOptions::grasp says how a gripper holds the
//    ring. Friction (docs/physics.md): at a grasp event the gripper is commanded shut against its
//    force limit and the plan clock stands (the arms hold the reference) until both pads are on
//    the tube and the fingers are still (GripOptions; ~0.03 s), then the support lets go and the
//    rest of the plan is delayed by the wait; at a release the fingers follow the plan again (they
//    open). Weld: a weld where the gripper has the ring, made only if both pads touch the tube
//    (else the verdict fails, "grasp without contact"). The ring's support at the start/goal:
//    "fixture" holds it in place while no gripper does, "resting" is contact only.
//  - Disturbances (exec/disturbance) and replanning (exec/replanning), when asked for.
//  - Measurements and verdict (exec/measurements).
//  - Gravity is on (the model's option), nothing else in the model is changed.
#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "exec/constraints.hpp"
#include "exec/disturbance.hpp"
#include "exec/measurements.hpp"
#include "exec/replanning.hpp"
#include "plan/plan.hpp"
#include "sim/pose.hpp"

namespace tangle::exec {

// What a frame consumer gets: the state, and the text an overlay needs.
struct FrameInfo {
  const mjModel* m = nullptr;
  const mjData* d = nullptr;
  std::string problem;
  double time = 0;          // simulated seconds
  double duration = 0;      // simulated seconds of the whole run (plan + settle)
  std::string phase;        // plan::name of the phase of the plan sample being played
  plan::Holder holder = plan::Holder::None;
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

// Makes the grasp and support constraints for the executor's own model (which it may change).
using ConstraintsFactory =
    std::function<std::unique_ptr<RingConstraints>(mjModel* m, const ExecScene& scene, const std::string& where)>;

struct ExecOptions : VerdictLimits {
  double frameRate = 30;          // frames per simulated second for the FrameSink
  double settleTime = 1.0;        // physics seconds after the last sample before measuring
  GraspMode grasp = GraspMode::Friction;
  GripOptions grip;
  bool gravityCompensation = true;
  bool velocityFeedforward = true;
  ConstraintsFactory constraints;  // empty: the constraints of `grasp`
  Disturbance disturbance;
  // Disturbances and replanning. Without a replanner a disturbance is applied and the plan
  // followed on (the verdict shows what it did).
  std::vector<DisturbanceSpec> disturbances;
  Replanner replanner;
  // m: the ring this far from the plan's ring at a sample -> replan (undisturbed runs stay
  // within ~2.9 mm: servo tracking and the soft grasp welds)
  double replanPosition = 0.004;
  double replanAngle = 0.05;       // rad
  ReplanOptions replanning;
  // m: a push stops this close to what it was not already touching; a little above the level-1
  // planning clearance (0.5 mm), so that the replanner can start from where it left the ring.
  double disturbanceClearance = 0.0006;
};

struct ExecutionResult : Measured {
  bool passed = false;
  std::vector<std::string> reasons;  // empty when passed
  std::string plan, model, problem;

  sim::Pose finalRing, goalRing;
  double finalPositionError = 0, finalAngleError = 0;
  sim::TiltTwist finalTiltTwist;  // finalAngleError split about the ring's own axis (its z)
  double finalSpeed = 0, finalSpin = 0;  // m/s, rad/s: the ring at the end of the settle
  std::string graspMode;                 // "friction" or "weld"
  SupportRecord startSupport, goalSupport;
  double gripWait = 0;                   // s the plan clock stood for grips in all

  int samples = 0, events = 0, grasps = 0, releases = 0, frames = 0;
  long steps = 0;
  double timestep = 0, simTime = 0, wallTime = 0;
  double cpuTime = 0;  // s of the playback thread's CPU (the step loop, frames included)
  ExecOptions options;
  std::vector<ReplanRecord> replans;
  std::vector<AppliedDisturbance> disturbancesApplied;
  plan::Plan executed;                           // the plan as played (spliced after replans)

  nlohmann::json toJson() const;
};

// Plays `plan` on the model in `sceneXml`. Throws InputError when the plan does not fit the
// model (a joint, actuator or weld missing). The verdict is in the result, not an exception.
ExecutionResult execute(const plan::Plan& plan, const std::string& sceneXml, const ExecOptions& options = {},
                        FrameSink* sink = nullptr);

}  // namespace tangle::exec

// Transitional spellings: render/ and apps/cmd_render.cpp (changed on other branches right now)
// still write these as sim::. The same types, not a second vocabulary; drop once they say
// exec:: / plan::.
namespace tangle::sim {
using exec::ExecOptions;
using exec::ExecutionResult;
using exec::FrameInfo;
using exec::FrameSink;
using exec::execute;
using plan::Holder;
using plan::Plan;
using plan::readPlan;
inline std::string holderName(plan::Holder h) { return plan::nameString(h); }
}  // namespace tangle::sim
