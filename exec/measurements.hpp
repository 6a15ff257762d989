#pragma once
// What playback measures (servo tracking per joint and group, penetration by body category, the
// ring against the plan's ring at every sample) and the verdict drawn from it.
#include <mujoco/mujoco.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "exec/constraints.hpp"
#include "exec/scene.hpp"
#include "exec/servos.hpp"
#include "plan/plan.hpp"

namespace tangle::exec {

struct GroupTracking {
  std::string group;        // right_arm, left_arm, right_gripper, left_gripper
  double maxError = 0;      // rad
  double rmsError = 0;      // rad, over steps and joints of the group
  std::string worstJoint;
  double worstTime = 0;
};

// The measured part of ExecutionResult (exec/executor.hpp).
struct Measured {
  double maxPenetration = 0;         // m (positive = overlap)
  double penetrationTime = 0;
  std::string penetrationPair;       // "ring_seg03 (ring) vs card_top (card)"
  std::vector<std::pair<std::string, double>> penetrationByCategory;  // "robot-ring" -> depth
  std::vector<GroupTracking> tracking;
  std::vector<std::pair<std::string, double>> jointMaxError;  // per plan joint
  double ringDeviation = 0, ringDeviationAngle = 0;
  int ringDeviationSample = -1, ringDeviationAngleSample = -1;
};

// The verdict's thresholds (ExecOptions).
struct VerdictLimits {
  double maxFinalPosition = 0.005;        // m, final ring pose vs goal_ring
  double maxFinalAngle = 0.05;            // rad
  double maxPenetration = 0.001;          // m
  double maxRingDeviation = 0.01;         // m, ring vs the plan's ring at every sample time
  double maxRingDeviationAngle = 0.1;     // rad
};

class Measurements {
 public:
  explicit Measurements(size_t servoCount) : jointMax_(servoCount, 0.0), jointMaxTime_(servoCount, 0.0) {}

  // After mj_step1 at t: the servos' errors against their reference, and every contact deeper
  // than zero that the ring's constraints do not own.
  void step(double t, const mjModel* m, const mjData* d, const Servos& servos, const ExecScene& scene,
            const RingConstraints& constraints, plan::Holder holder);
  // The ring (world, now) against plan sample `index`.
  void ringAtSample(const sim::Pose& ring, const plan::Sample& s, int index);

  // Everything measured, per joint and group named by the plan's joints.
  Measured finish(const Servos& servos, const plan::Plan& p) const;

 private:
  std::vector<double> jointMax_, jointMaxTime_;
  double groupSq_[4] = {0, 0, 0, 0};
  long groupN_[4] = {0, 0, 0, 0};
  std::map<std::pair<int, int>, double> byCategory_;
  Measured m_;
};

// The verdict's reasons (empty: passed) from the final ring error, the measurements and the
// final state of d.
std::vector<std::string> verdict(const Measured& m, double finalPositionError, double finalAngleError,
                                 const VerdictLimits& limits, const mjModel* model, const mjData* d);

}  // namespace tangle::exec
