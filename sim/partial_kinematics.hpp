#pragma once
// Forward kinematics for collision checking: only the bodies whose pose can have changed since
// the last call on the same mjData (their joints, mocap pose or an ancestor changed), and of
// their geoms only the collidable ones. Each pose is computed with the same MuJoCo calls in the
// same order as mj_kinematics (MuJoCo 2.2.2), so it is bit-identical to what mj_kinematics
// writes (tests/test_collision_driver.cpp compares them bit for bit).
#include <mujoco/mujoco.h>

#include <vector>

namespace tangle::sim {

class PartialKinematics {
 public:
  explicit PartialKinematics(const mjModel* m);

  // What one mjData last held. A fresh State (or one after reset()) recomputes everything.
  struct State {
    bool initialised = false;
    std::vector<mjtNum> qpos, mocapPos, mocapQuat;  // the inputs of the last update
    std::vector<int> moved;                         // the bodies the last update recomputed
    std::vector<char> dirty;                        // scratch of update()
    void reset() { initialised = false; }
  };

  // Normalises d->qpos quaternions (as mj_kinematics does), then recomputes xpos/xquat/xmat of
  // every body whose inputs changed and geom_xpos/geom_xmat of its collidable geoms (xipos/ximat
  // too where such a geom is placed in the inertial frame), listing them in s.moved. Other
  // mjData outputs (visual geoms, sites, joint axes) are left as they were.
  void update(const mjModel* m, mjData* d, State& s) const;

  // Geoms with contype or conaffinity set, per body.
  const std::vector<int>& collidableGeoms(int body) const { return geoms_[body]; }

 private:
  void computeBody(const mjModel* m, mjData* d, int b) const;
  std::vector<std::vector<int>> geoms_;
  std::vector<char> needsInertialFrame_;
  std::vector<int> qposBody_;  // the body each qpos value moves
};

}  // namespace tangle::sim
