// The grasp set (paper Fig. 6): 24 distinct grasps per arm, each putting the tube between the
// finger pads, checked with MuJoCo's contacts in the full scene for both arms.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "planner/robot/robot.hpp"
#include "planner/grasp/grasp_set.hpp"
#include "planner/robot/ik.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"
#include "tests/scene_robot_fixture.hpp"

using namespace tangle;

namespace {

class GraspSetTest : public testutil::SceneRobotTest {
 protected:
  void SetUp() override {
    SceneRobotTest::SetUp();
    puzzle_ = sim::Puzzle::find(model_.get(), "models/scene.xml");
    grasps_ = planner::makeGraspSet(puzzle_.ring);
  }

  struct Touch {
    std::set<int> bodies;      // gripper bodies the ring touches or penetrates
    double deepest = 0;        // deepest penetration (m, positive = overlap)
  };
  // The ring placed in arm s's gripper at grasp g (arm at its "side" keyframe, fingers at
  // `finger`): which gripper bodies it touches.
  Touch place(plan::Arm s, const planner::Grasp& g, double finger) {
    const mjModel* m = model_.get();
    mjData* d = data_.get();
    const int home = mj_name2id(m, mjOBJ_KEY, "home");
    std::vector<double> q(m->key_qpos + home * m->nq, m->key_qpos + (home + 1) * m->nq);
    robot_->setArm(q, s, robot_->keyArm("side", s));
    robot_->setFingers(q, s, finger);
    mju_copy(d->qpos, q.data(), m->nq);
    mj_kinematics(m, d);
    const sim::Pose tool = planner::toolPose(d, robot_->arm(s));
    std::vector<double> withRing = q;
    puzzle_.setRingPose(withRing, tool * g.ringToTool.inverse());
    mju_copy(d->qpos, withRing.data(), m->nq);
    mj_kinematics(m, d);
    mj_collision(m, d);
    const auto& gripper = robot_->arm(s).gripperBodies;
    Touch t;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
      if (b2 == puzzle_.ringBody) std::swap(b1, b2);
      if (b1 != puzzle_.ringBody || std::find(gripper.begin(), gripper.end(), b2) == gripper.end()) continue;
      if (c.dist > 0) continue;  // within the margin, not touching
      t.bodies.insert(b2);
      t.deepest = std::max(t.deepest, -c.dist);
    }
    return t;
  }
  std::string bodyName(int b) const { return mj_id2name(model_.get(), mjOBJ_BODY, b); }

  sim::Puzzle puzzle_;
  std::vector<planner::Grasp> grasps_;
};

TEST_F(GraspSetTest, TwentyFourDistinctGraspsPerArm) {
  ASSERT_EQ(grasps_.size(), 24u);
  std::set<std::string> names;
  for (size_t i = 0; i < grasps_.size(); ++i) {
    EXPECT_EQ(grasps_[i].id, static_cast<int>(i));
    names.insert(grasps_[i].name);
    for (size_t j = 0; j < i; ++j) {
      const sim::Pose& a = grasps_[i].ringToTool;
      const sim::Pose& b = grasps_[j].ringToTool;
      // Distinct: another place on the ring, or the same place turned by at least 90 degrees.
      const bool elsewhere = (a.p - b.p).norm() > 0.01;
      const bool turned = a.q.angularDistance(b.q) > M_PI / 2 - 1e-9;
      EXPECT_TRUE(elsewhere || turned) << grasps_[i].name << " vs " << grasps_[j].name;
    }
    // The tube runs along the tool z axis through the tool origin: the origin lies on one
    // capsule's axis and tool z is parallel to it.
    const sim::Pose& g = grasps_[i].ringToTool;
    bool onAxis = false;
    for (const auto& [e0, e1] : puzzle_.ring.axes) {
      const Eigen::Vector3d d = (e1 - e0).normalized();
      const double t = (g.p - e0).dot(d);
      if (t < 0 || t > (e1 - e0).norm() || (g.p - e0 - t * d).norm() > 1e-9) continue;
      onAxis = true;
      EXPECT_NEAR(std::abs((g.q * Eigen::Vector3d::UnitZ()).dot(d)), 1.0, 1e-12) << grasps_[i].name;
    }
    EXPECT_TRUE(onAxis) << grasps_[i].name;
  }
  EXPECT_EQ(names.size(), 24u);
  // Fig. 6's split: 6 positions x sideways / aligned x regular / flipped.
  for (int p = 0; p < 6; ++p)
    for (int v = 0; v < 4; ++v) {
      const planner::Grasp& g = grasps_[static_cast<size_t>(p * 4 + v)];
      EXPECT_EQ(g.position, p);
      EXPECT_EQ(g.aligned, (v & 2) != 0);
      EXPECT_EQ(g.flipped, (v & 1) != 0);
    }
}

// What "flipped" turns about (plan::GraspSet). Paper: the approach is the regular grasp's, the
// tube reversed. Faces: an aligned flipped grasp comes from the ring's other face (approach along
// +z instead of -z), at the same tube point; sideways grasps are the paper's. And the pads still
// close on the tube for both arms with the faces set.
TEST_F(GraspSetTest, FlippedIsTheOtherWristRollOrTheOtherFace) {
  const auto faces = planner::makeGraspSet(puzzle_.ring, plan::GraspSet::Faces);
  ASSERT_EQ(faces.size(), grasps_.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    const planner::Grasp &p = grasps_[i], &f = faces[i];
    const Eigen::Vector3d pApproach = p.ringToTool.q * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d fApproach = f.ringToTool.q * Eigen::Vector3d::UnitX();
    EXPECT_EQ(p.name, f.name);
    EXPECT_LT((p.ringToTool.p - f.ringToTool.p).norm(), 1e-12) << f.name;
    if (f.aligned && f.flipped) {
      EXPECT_NEAR(fApproach.z(), 1.0, 1e-9) << f.name << ": from the -z face toward +z";
      EXPECT_NEAR(pApproach.z(), -1.0, 1e-9) << p.name;
    } else {
      EXPECT_LT(sim::angleBetween(p.ringToTool.q, f.ringToTool.q), 1e-9) << f.name;
    }
  }
  grasps_ = faces;
  for (plan::Arm s : {plan::Arm::Right, plan::Arm::Left})
    for (const planner::Grasp& g : grasps_) {
      const Touch closed = place(s, g, g.closedFinger);
      EXPECT_EQ(closed.bodies.size(), 2u) << g.name << ": the closed pads do not (only) press on the tube";
      EXPECT_LE(closed.deepest, 0.001) << g.name;
    }
}

// All 48 (arm, grasp) pairs: open, the tube sits free between the fingers; closed, both finger
// tips press on it (by the 1 mm squeeze, no deeper) and nothing else of the gripper touches it.
TEST_F(GraspSetTest, TubeSitsBetweenTheFingerPadsForBothArms) {
  for (plan::Arm s : {plan::Arm::Right, plan::Arm::Left}) {
    const std::string p = s == plan::Arm::Right ? "r_" : "l_";
    const int leftTip = mj_name2id(model_.get(), mjOBJ_BODY, (p + "gripper_l_finger_tip_link").c_str());
    const int rightTip = mj_name2id(model_.get(), mjOBJ_BODY, (p + "gripper_r_finger_tip_link").c_str());
    ASSERT_GE(leftTip, 0);
    ASSERT_GE(rightTip, 0);
    for (const planner::Grasp& g : grasps_) {
      const Touch open = place(s, g, planner::Robot::kFingerOpen);
      EXPECT_TRUE(open.bodies.empty()) << p << g.name << ": the open gripper touches the ring, e.g. "
                                       << (open.bodies.empty() ? "" : bodyName(*open.bodies.begin()));
      const Touch closed = place(s, g, g.closedFinger);
      EXPECT_TRUE(closed.bodies.count(leftTip) && closed.bodies.count(rightTip))
          << p << g.name << ": the closed fingers do not both press on the tube";
      EXPECT_EQ(closed.bodies.size(), 2u) << p << g.name << ": more than the two finger tips touch the ring";
      EXPECT_LE(closed.deepest, 0.001) << p << g.name;  // the 1 mm squeeze, 0.5 mm a side
    }
  }
}

// The placement test can fail: the same grasp moved 3 cm along its approach axis (tube out of
// the fingers' reach) holds nothing.
TEST_F(GraspSetTest, AGraspOffTheTubeHoldsNothing) {
  planner::Grasp off = grasps_[0];
  off.ringToTool.p -= 0.03 * (off.ringToTool.q * Eigen::Vector3d::UnitX());
  EXPECT_TRUE(place(plan::Arm::Right, off, off.closedFinger).bodies.empty());
}

}  // namespace
