#pragma once
// Damped-least-squares inverse kinematics for one 7-dof arm, on its chain from the compiled model.
#include <mujoco/mujoco.h>

#include "planner/robot/robot.hpp"
#include "sim/pose.hpp"

namespace tangle::planner {

struct IkOptions {
  int maxIterations = 50;
  double damping = 0.02;         // lambda of (J J^T + lambda^2 I)^-1, in (m, rad) units
  double positionTolerance = 5e-4;  // the convergence bound: 0.5 mm ...
  double rotationTolerance = 5e-3;  // ... and 0.005 rad
  double maxStep = 0.2;          // largest joint change per iteration (rad)
  // Once within the tolerances, go on (up to polishIterations more) toward these tighter ones.
  // Convergence is still judged by the tolerances above; the polish keeps a held ring where its
  // grasp put it in the tool: errors just under the tolerance, on opposite sides at two samples
  // of one hold, add up to twice the tolerance of drift in the hand. 0: no polish.
  double polishPositionTolerance = 0;
  double polishRotationTolerance = 0;
  int polishIterations = 0;
};

// The polish level 2 uses wherever the arm holds (or is about to hold) the ring: 20 um / 2e-4 rad,
// ~1/25 of the tolerance (the ring then moves < 0.05 mm in the hand over a hold).
inline IkOptions withGripPolish(IkOptions o) {
  o.polishPositionTolerance = 2e-5;
  o.polishRotationTolerance = 2e-4;
  o.polishIterations = 10;
  return o;
}

struct IkResult {
  bool converged = false;
  double positionError = 0, rotationError = 0;
  int iterations = 0;
};

// Moves only `arm`'s joints in d->qpos (from their current values: the seed) so the tool site
// reaches `target` (world). Limited joints are clamped to their range. Poses and Jacobians come
// from the arm's ArmChain (equal to MuJoCo's to round-off), not from d: d's kinematics are
// not updated, only d->qpos.
IkResult solveIk(mjData* d, const ArmInfo& arm, const sim::Pose& target, const IkOptions& o = {});

// The tool site's world pose in d (kinematics must be current).
sim::Pose toolPose(const mjData* d, const ArmInfo& arm);

}  // namespace tangle::planner
