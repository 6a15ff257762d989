#pragma once
// What level 2's search builds: a track of full-state frames with their holder and phase, the
// grasp and release marks in it, and the free arm motions it contains (kept so that only the
// final track's motions are simplified: the search discards many). It becomes the plan's samples
// and events at the end.
#include <ompl/base/PlannerTerminationCondition.h>

#include <cstdint>
#include <vector>

#include "plan/holding.hpp"
#include "plan/plan.hpp"
#include "planner/motion/arm_planner.hpp"
#include "planner/world/manip_world.hpp"

namespace tangle::planner {

struct Frame {
  std::vector<double> state;  // full qpos
  plan::Holder holder;
  plan::Phase phase;
};

struct Mark {
  size_t frame;  // the event happens at this frame
  plan::EventType type;
  Arm arm;
  int graspId;   // a release's id is filled in from the arm's grasp (fillPlan)
};

// A free arm motion inside a track: frames [first, first + count) interpolate `waypoints` for
// arm `side`, everything else as in `base`.
struct Motion {
  size_t first, count;
  Arm side;
  std::vector<ArmQ> waypoints;
  std::vector<double> base;
  plan::Holder holder;
  plan::Phase phase;
  std::uint64_t seed;  // of its plan, reused for its simplification
};

struct Track {
  std::vector<Frame> frames;
  std::vector<Mark> marks;
  std::vector<Motion> motions;
  int switches = 0;

  void append(const Track& b);  // b after this, its frame indices shifted
  // Drops the first frame (the state it starts from, already in the track it is appended to).
  void dropFirstFrame();
};

// Shortens the free arm motions (OMPL reduceVertices + shortcutPath in the scene each was planned
// in, each from its own seed, so on several threads at once) and splices them in, last first so
// earlier frame indices stay put. False, and `t` unchanged, if the deadline came before every
// motion was simplified: a plan with some motions left as RRTConnect's would depend on the
// machine's speed, not on the seed alone. `seconds`: the time it took.
bool simplifyMotions(Track& t, const ManipWorld& w, const ompl::base::PlannerTerminationCondition& ptc, int workers,
                     double& seconds);

// The plan's samples (time-stamped from 0 by the joint and ring speed limits, continuous joints
// unwrapped) and events (a release carries the id of the grasp it ends; `initial`: the grasps
// held when the track begins, for replans) from the track.
void fillPlan(const Track& t, const ManipWorld& w, const plan::Hold& initial, plan::Plan& p);

}  // namespace tangle::planner
