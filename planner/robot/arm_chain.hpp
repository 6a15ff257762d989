#pragma once
// The kinematic chain from the world to one tool site, read from the compiled model, for IK that
// does not run MuJoCo's kinematics of the whole scene at every iteration (mj_kinematics and
// mj_comPos over ~60 bodies cost ~20 times this chain's 15 links). Same formulas as
// mj_kinematics (body offset, then each joint about its anchor), so poses agree to round-off;
// tests/test_arm_chain.cpp holds it to MuJoCo's site poses and Jacobians.
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "sim/pose.hpp"

namespace tangle::planner {

class ArmChain {
 public:
  ArmChain() = default;
  // `dofQposAdr`: qpos addresses of the joints the Jacobian is wanted for (the arm's 7), in
  // that order. Throws InputError(where, ...) if the chain holds a ball or free joint or misses
  // one of them.
  ArmChain(const mjModel* m, int site, const std::array<int, 7>& dofQposAdr, const std::string& where);

  struct Result {
    sim::Pose tool;
    Eigen::Matrix<double, 6, 7> jacobian;  // rows: linear (3), angular (3); world frame
  };
  // Tool pose for the joint values in `qpos` (a full qpos vector); the Jacobian if asked.
  Result evaluate(const mjtNum* qpos, bool withJacobian) const;

 private:
  struct Joint {
    bool hinge;
    int qposAdr;
    double qpos0;
    Eigen::Vector3d pos, axis;  // in the body frame
    int armIndex;               // column of the Jacobian, or -1
  };
  struct Link {
    Eigen::Vector3d pos;
    Eigen::Quaterniond quat;
    std::vector<Joint> joints;
  };
  std::vector<Link> links_;  // world's child first
  Eigen::Vector3d sitePos_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond siteQuat_ = Eigen::Quaterniond::Identity();
};

}  // namespace tangle::planner
