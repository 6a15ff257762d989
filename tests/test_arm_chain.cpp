// The IK's arm chain (planner/robot/arm_chain) must give MuJoCo's own tool-site poses and
// Jacobians in the full scene, for random arm, torso and finger values.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <random>
#include <vector>

#include "planner/robot/robot.hpp"
#include "planner/robot/ik.hpp"
#include "tests/scene_robot_fixture.hpp"
#include "sim/world.hpp"

using namespace tangle;

namespace {

class ArmChainTest : public testutil::SceneRobotTest {
 protected:
  // Random joint values for every hinge and slide joint of the model, within its range when it
  // has one (so the torso and fingers move too), the rest as qpos0.
  void randomQpos(std::mt19937& rng) {
    const mjModel* m = model_.get();
    mju_copy(data_->qpos, m->qpos0, m->nq);
    std::uniform_real_distribution<double> u(0, 1);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
      const double lo = m->jnt_limited[j] ? m->jnt_range[2 * j] : -M_PI;
      const double hi = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : M_PI;
      data_->qpos[m->jnt_qposadr[j]] = lo + (hi - lo) * u(rng);
    }
  }
  // fn(arm, tool pose) for each arm at 100 random configurations (d->qpos there; fn may move it).
  template <class Fn>
  void forRandomToolPoses(std::mt19937& rng, Fn fn) {
    for (int i = 0; i < 100; ++i) {
      randomQpos(rng);
      mj_kinematics(model_.get(), data_.get());
      for (plan::Arm s : {plan::Arm::Right, plan::Arm::Left}) {
        const planner::ArmInfo& arm = robot_->arm(s);
        fn(s, arm, planner::toolPose(data_.get(), arm));
      }
    }
  }
};

TEST_F(ArmChainTest, PoseAndJacobianEqualMujocos) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  std::mt19937 rng(5);
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  double worstP = 0, worstR = 0, worstJ = 0;
  for (int i = 0; i < 300; ++i) {
    randomQpos(rng);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    for (plan::Arm s : {plan::Arm::Right, plan::Arm::Left}) {
      const planner::ArmInfo& arm = robot_->arm(s);
      const auto k = arm.chain.evaluate(d->qpos, true);
      const sim::Pose truth = planner::toolPose(d, arm);
      worstP = std::max(worstP, (k.tool.p - truth.p).norm());
      worstR = std::max(worstR, k.tool.q.angularDistance(truth.q));
      mj_jacSite(m, d, jacp.data(), jacr.data(), arm.toolSite);
      for (int c = 0; c < 7; ++c)
        for (int r = 0; r < 3; ++r) {
          worstJ = std::max(worstJ, std::abs(k.jacobian(r, c) - jacp[r * m->nv + arm.dofAdr[c]]));
          worstJ = std::max(worstJ, std::abs(k.jacobian(3 + r, c) - jacr[r * m->nv + arm.dofAdr[c]]));
        }
    }
  }
  EXPECT_LT(worstP, 1e-9);
  EXPECT_LT(worstR, 1e-9);
  EXPECT_LT(worstJ, 1e-9);
}

// The IK converges (in MuJoCo's own terms) to reachable poses: targets are the tool poses of
// random configurations, seeds are the arm's "side" keyframe.
TEST_F(ArmChainTest, IkReachesPosesMujocoConfirms) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  std::mt19937 rng(9);
  int converged = 0, tried = 0;
  forRandomToolPoses(rng, [&](plan::Arm s, const planner::ArmInfo& arm, const sim::Pose& target) {
    std::vector<double> q(d->qpos, d->qpos + m->nq);
    robot_->setArm(q, s, robot_->keyArm("side", s));
    mju_copy(d->qpos, q.data(), m->nq);
    planner::IkOptions o;
    o.maxIterations = 300;
    ++tried;
    if (!planner::solveIk(d, arm, target, o).converged) return;
    mj_kinematics(m, d);
    const sim::Pose reached = planner::toolPose(d, arm);
    EXPECT_LE((reached.p - target.p).norm(), o.positionTolerance + 1e-9);
    EXPECT_LE(reached.q.angularDistance(target.q), o.rotationTolerance + 1e-9);
    for (int k = 0; k < 7; ++k) {
      EXPECT_GE(d->qpos[arm.qposAdr[k]], arm.lower[k]);
      EXPECT_LE(d->qpos[arm.qposAdr[k]], arm.upper[k]);
    }
    ++converged;
  });
  // Far targets from one seed do not all converge (local method, joint limits); most must.
  EXPECT_GT(converged, tried / 2) << converged << " of " << tried;
}

// The grip polish (planner::withGripPolish): the same targets converge with and without it
// (convergence is judged by the IK tolerance alone), and with it the tool ends within the polish
// tolerance, in MuJoCo's terms, where without it it stops anywhere inside the 0.5 mm / 0.005 rad
// (the drift of a held ring between two samples of one hold). Seeds: the target's own
// configuration moved by up to 0.05 rad per joint, as a follow step's previous solution is.
TEST_F(ArmChainTest, GripPolishTightensConvergedSolutions) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  int both = 0, polished = 0, looseAboveBound = 0;
  forRandomToolPoses(rng, [&](plan::Arm, const planner::ArmInfo& arm, const sim::Pose& target) {
    std::vector<double> seed(d->qpos, d->qpos + m->nq);
    for (int k = 0; k < 7; ++k)
      seed[arm.qposAdr[k]] = std::clamp(seed[arm.qposAdr[k]] + jitter(rng), arm.lower[k], arm.upper[k]);
    planner::IkOptions loose;
    loose.maxIterations = 20;
    const planner::IkOptions tight = planner::withGripPolish(loose);
    mju_copy(d->qpos, seed.data(), m->nq);
    const bool a = planner::solveIk(d, arm, target, loose).converged;
    mj_kinematics(m, d);
    const sim::Pose looseAt = planner::toolPose(d, arm);
    mju_copy(d->qpos, seed.data(), m->nq);
    const planner::IkResult r = planner::solveIk(d, arm, target, tight);
    EXPECT_EQ(a, r.converged);
    if (!a || !r.converged) return;
    ++both;
    mj_kinematics(m, d);
    const sim::Pose reached = planner::toolPose(d, arm);
    EXPECT_NEAR((reached.p - target.p).norm(), r.positionError, 1e-9);
    if ((reached.p - target.p).norm() <= tight.polishPositionTolerance + 1e-12 &&
        reached.q.angularDistance(target.q) <= tight.polishRotationTolerance + 1e-12)
      ++polished;
    if ((looseAt.p - target.p).norm() > tight.polishPositionTolerance) ++looseAboveBound;
  });
  ASSERT_GT(both, 100);
  EXPECT_GE(polished, both * 9 / 10) << polished << " of " << both;
  // Without the polish the IK stops at the first iterate inside the tolerance.
  EXPECT_GT(looseAboveBound, 0);
}

}  // namespace
