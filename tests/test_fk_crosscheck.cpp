// Forward kinematics of models/pr2/pr2.xml (MuJoCo) against an independent Eigen walk of
// models/pr2/pr2.urdf (modelgen::UrdfChain), and both against the fact sheet's FK values.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "modelgen/urdf_chain.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace {

using tangle::modelgen::UrdfChain;

const std::string kUrdf = tangle::sim::sourcePath("models/pr2/pr2.urdf");
const std::string kMjcf = tangle::sim::sourcePath("models/pr2/pr2.xml");

Eigen::Isometry3d sitePose(const mjModel* m, const mjData* d, int site) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1],
                                    d->site_xpos[3 * site + 2]);
  T.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
  (void)m;
  return T;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::Quaterniond(a.transpose() * b).normalized().angularDistance(Eigen::Quaterniond::Identity());
}

class FkCrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = tangle::sim::loadModel(kMjcf);
    data_ = tangle::sim::makeData(model_.get());
  }
  // Sets the chain's joints in MuJoCo's qpos by name and runs kinematics.
  void apply(const UrdfChain& chain, const Eigen::VectorXd& q) {
    mj_resetData(model_.get(), data_.get());
    for (std::size_t i = 0; i < chain.dofs(); ++i) {
      const int j = tangle::sim::requireId(model_.get(), mjOBJ_JOINT, chain.jointNames()[i], kMjcf);
      data_->qpos[model_->jnt_qposadr[j]] = q[static_cast<Eigen::Index>(i)];
    }
    mj_kinematics(model_.get(), data_.get());
  }
  tangle::sim::ModelPtr model_;
  tangle::sim::DataPtr data_;
};
// Lower-case suite names so `ctest -R fk` selects these tests.
using fk_crosscheck = FkCrossCheck;

TEST_F(fk_crosscheck, ChainJointOrder) {
  const UrdfChain chain(kUrdf, "base_footprint", "r_gripper_tool_frame");
  const std::vector<std::string> expected = {
      "torso_lift_joint",       "r_shoulder_pan_joint", "r_shoulder_lift_joint",
      "r_upper_arm_roll_joint", "r_elbow_flex_joint",   "r_forearm_roll_joint",
      "r_wrist_flex_joint",     "r_wrist_roll_joint"};
  EXPECT_EQ(chain.jointNames(), expected);
  EXPECT_TRUE(chain.continuous(5));
  EXPECT_TRUE(chain.continuous(7));
  EXPECT_DOUBLE_EQ(chain.upper(0), 0.33);
}

TEST_F(fk_crosscheck, RandomConfigurationsAgreeWithMujoco) {
  for (const std::string side : {"r", "l"}) {
    const UrdfChain chain(kUrdf, "base_footprint", side + "_gripper_tool_frame");
    const int site = tangle::sim::requireId(model_.get(), mjOBJ_SITE, side + "_gripper_tool_frame", kMjcf);
    std::mt19937 rng(side == "r" ? 20240601u : 20240602u);
    double worstPos = 0, worstRot = 0;
    for (int trial = 0; trial < 250; ++trial) {
      Eigen::VectorXd q(static_cast<Eigen::Index>(chain.dofs()));
      for (std::size_t i = 0; i < chain.dofs(); ++i) {
        const double lo = chain.continuous(i) ? -M_PI : chain.lower(i);
        const double hi = chain.continuous(i) ? M_PI : chain.upper(i);
        q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      apply(chain, q);
      const Eigen::Isometry3d mj = sitePose(model_.get(), data_.get(), site);
      const Eigen::Isometry3d ref = chain.tipPose(q);
      const double dp = (mj.translation() - ref.translation()).norm();
      const double dr = rotationAngle(mj.linear(), ref.linear());
      worstPos = std::max(worstPos, dp);
      worstRot = std::max(worstRot, dr);
      ASSERT_LT(dp, 1e-6) << side << " trial " << trial << " q = " << q.transpose();
      ASSERT_LT(dr, 1e-6) << side << " trial " << trial << " q = " << q.transpose();
    }
    RecordProperty(side + "_worst_position_error", std::to_string(worstPos));
    RecordProperty(side + "_worst_rotation_error", std::to_string(worstRot));
  }
}

struct FkCase {
  const char* name;
  std::string side;
  std::array<double, 7> q;
  const char* link;  // chain tip: tool frame, elbow or wrist link
  Eigen::Vector3d expected;
};

TEST_F(fk_crosscheck, FactSheetValues) {
  const std::array<double, 7> zero = {0, 0, 0, 0, 0, 0, 0};
  const std::array<double, 7> lTucked = {0.06024, 1.248526, 1.789070, -1.683386, -1.7343417, -0.0962141, -0.0864407};
  const std::array<double, 7> rTucked = {-0.023593, 1.1072800, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436};
  const std::array<double, 7> lUntucked = {0.4, 1.0, 0.0, -2.05, 0.0, -0.1, 0.0};
  const std::array<double, 7> rUntucked = {-0.4, 1.0, 0.0, -2.05, 0.0, -0.1, 0.0};
  const std::array<double, 7> rUp = {-0.4, 0.0, 0.0, -2.05, 0.0, -0.1, 0.0};
  const FkCase cases[] = {
      {"zero r tool", "r", zero, "gripper_tool_frame", {0.951, -0.188, 0.7907}},
      {"zero l tool", "l", zero, "gripper_tool_frame", {0.951, 0.188, 0.7907}},
      {"zero r elbow", "r", zero, "elbow_flex_link", {0.45, -0.188, 0.7907}},
      {"zero r wrist", "r", zero, "wrist_flex_link", {0.771, -0.188, 0.7907}},
      {"tucked l tool", "l", lTucked, "gripper_tool_frame", {0.103, -0.293, 0.433}},
      {"tucked l elbow", "l", lTucked, "elbow_flex_link", {0.176, 0.202, 0.411}},
      {"tucked r tool", "r", rTucked, "gripper_tool_frame", {0.009, 0.031, 0.506}},
      {"tucked r elbow", "r", rTucked, "elbow_flex_link", {0.229, -0.195, 0.433}},
      {"untucked l tool", "l", lUntucked, "gripper_tool_frame", {0.456, 0.402, 0.897}},
      {"untucked r tool", "r", rUntucked, "gripper_tool_frame", {0.456, -0.402, 0.897}},
      {"untucked l wrist", "l", lUntucked, "wrist_flex_link", {0.388, 0.373, 0.733}},
      {"untucked r elbow", "r", rUntucked, "elbow_flex_link", {0.241, -0.311, 0.454}},
      {"r_arm_up tool", "r", rUp, "gripper_tool_frame", {0.184, -0.287, 1.226}},
  };
  for (const FkCase& c : cases) {
    const std::string tip = c.side + "_" + c.link;
    const UrdfChain chain(kUrdf, "base_footprint", tip);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(chain.dofs()));
    for (Eigen::Index i = 1; i < q.size(); ++i) q[i] = c.q[static_cast<std::size_t>(i - 1)];  // [0] = torso
    const Eigen::Vector3d ref = chain.tipPose(q).translation();
    EXPECT_LT((ref - c.expected).norm(), 1e-3) << c.name << ": chain " << ref.transpose();

    apply(chain, q);
    Eigen::Vector3d mj;
    if (std::string(c.link) == "gripper_tool_frame") {
      const int s = tangle::sim::requireId(model_.get(), mjOBJ_SITE, tip, kMjcf);
      mj = Eigen::Vector3d(data_->site_xpos[3 * s], data_->site_xpos[3 * s + 1], data_->site_xpos[3 * s + 2]);
    } else {
      const int b = tangle::sim::requireId(model_.get(), mjOBJ_BODY, tip, kMjcf);
      mj = Eigen::Vector3d(data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2]);
    }
    EXPECT_LT((mj - c.expected).norm(), 1e-3) << c.name << ": MuJoCo " << mj.transpose();
  }
}

TEST_F(fk_crosscheck, TorsoLiftRaisesTheShoulders) {
  const UrdfChain chain(kUrdf, "base_footprint", "l_shoulder_pan_link");
  Eigen::VectorXd q(2);
  q << 0.33, 0.0;
  EXPECT_NEAR(chain.tipPose(q).translation().z(), 1.120675, 1e-12);
  EXPECT_NEAR(chain.tipPose(q).translation().x(), -0.05, 1e-12);
}

TEST(fk_urdf_chain_errors, BadLinksAreInputErrors) {
  EXPECT_THROW(UrdfChain(kUrdf, "base_footprint", "no_such_link"), tangle::InputError);
  EXPECT_THROW(UrdfChain(kUrdf, "r_gripper_palm_link", "base_link"), tangle::InputError);
  EXPECT_THROW(UrdfChain("/nonexistent/robot.urdf", "a", "b"), tangle::InputError);
}

}  // namespace
