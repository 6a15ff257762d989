#pragma once
// Tuning constants of level 2, in one place (docs/manipulation.md says where each comes from).
#include <Eigen/Core>

namespace tangle::planner::tuning {

inline constexpr double kPreGraspDistance = 0.05;  // approach / back-off: at least this far (m) ...
inline constexpr double kLineMaxDistance = 0.12;   // ... and on until clear for a free motion
// Directions tried for approach / back-off lines, in the tool frame (x = approach axis); all
// stay in the plane of the tube (tool x-z), so the open fingers never sweep into it.
inline const Eigen::Vector3d kLineDirections[] = {
    {-1, 0, 0}, {-0.7071, 0, 0.7071}, {-0.7071, 0, -0.7071}, {0, 0, 1}, {0, 0, -1}};
inline constexpr double kFingerStep = 0.02;        // finger joint change per sample (rad)
inline constexpr int kLooseGripTries = 3;         // finger openings tried for a back-off line, widest clear first
inline constexpr int kSwitchBackoff = 20;          // least path steps between hand-off points tried
inline constexpr int kSwitchTries = 6;             // hand-off points tried (spread over the hold) before a dead end
inline constexpr int kMinProgress = 15;            // a new grasp must carry the ring at least this far
inline constexpr int kCandidatesPerSwitch = 6;     // best candidates tried (then backtrack)
inline constexpr double kJointSpeed = 0.6;         // rad/s, for the plan's time stamps
inline constexpr double kRingSpeed = 0.04;         // m/s
inline constexpr double kMinDt = 0.004;            // s
inline constexpr int kWorkers = 2;                 // level 2's threads by default (SolveOptions::threads; 2-core machines)

}  // namespace tangle::planner::tuning
