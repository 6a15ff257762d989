// models/pr2/pr2.xml on its own: names, limits, actuators, couplings, masses, self-collision and
// gripper opening, all checked against the fact sheet (/work/shared/pr2-kinematics.md).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "sim/world.hpp"

namespace {

using tangle::sim::DataPtr;
using tangle::sim::ModelPtr;

const std::array<const char*, 7> kArm = {"shoulder_pan", "shoulder_lift", "upper_arm_roll",
                                         "elbow_flex",   "forearm_roll",  "wrist_flex",
                                         "wrist_roll"};
using ArmPose = std::array<double, 7>;

// Fact sheet §6 (pr2_tuck_arms_action).
const ArmPose kLTucked = {0.06024, 1.248526, 1.789070, -1.683386, -1.7343417, -0.0962141, -0.0864407};
const ArmPose kRTucked = {-0.023593, 1.1072800, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436};
const ArmPose kLUntucked = {0.4, 1.0, 0.0, -2.05, 0.0, -0.1, 0.0};
const ArmPose kRUntucked = {-0.4, 1.0, 0.0, -2.05, 0.0, -0.1, 0.0};
const ArmPose kZero = {0, 0, 0, 0, 0, 0, 0};

class Pr2Model : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = tangle::sim::loadModel(tangle::sim::sourcePath("models/pr2/pr2.xml")).release();
  }
  static void TearDownTestSuite() {
    mj_deleteModel(model_);
    model_ = nullptr;
  }
  void SetUp() override { data_ = tangle::sim::makeData(model_); }

  const mjModel* m() const { return model_; }
  mjData* d() const { return data_.get(); }

  int id(mjtObj type, const std::string& name) const {
    const int i = mj_name2id(model_, type, name.c_str());
    EXPECT_GE(i, 0) << name << " missing";
    return i;
  }
  void setJoint(const std::string& joint, double q) const {
    d()->qpos[m()->jnt_qposadr[id(mjOBJ_JOINT, joint)]] = q;
  }
  void setArm(const std::string& side, const ArmPose& q) const {
    for (std::size_t i = 0; i < kArm.size(); ++i) setJoint(side + "_" + kArm[i] + "_joint", q[i]);
  }
  void setGripper(const std::string& side, double theta) const {
    for (const char* f : {"_gripper_l_finger_joint", "_gripper_r_finger_joint",
                          "_gripper_l_finger_tip_joint", "_gripper_r_finger_tip_joint"})
      setJoint(side + f, theta);
  }
  // Body-pair names of every penetrating contact after mj_kinematics + mj_collision.
  std::vector<std::string> penetrations() const {
    mj_kinematics(m(), d());
    mj_collision(m(), d());
    std::vector<std::string> out;
    for (int i = 0; i < d()->ncon; ++i) {
      const mjContact& c = d()->contact[i];
      if (c.dist >= 0) continue;
      out.push_back(std::string(mj_id2name(m(), mjOBJ_GEOM, c.geom1)) + " / " +
                    mj_id2name(m(), mjOBJ_GEOM, c.geom2) + " dist " + std::to_string(c.dist));
    }
    return out;
  }
  bool touches(const std::string& bodyPrefix, const std::string& otherBody) const {
    mj_kinematics(m(), d());
    mj_collision(m(), d());
    for (int i = 0; i < d()->ncon; ++i) {
      const mjContact& c = d()->contact[i];
      if (c.dist >= 0) continue;
      const std::string b1 = mj_id2name(m(), mjOBJ_BODY, m()->geom_bodyid[c.geom1]);
      const std::string b2 = mj_id2name(m(), mjOBJ_BODY, m()->geom_bodyid[c.geom2]);
      if ((b1.rfind(bodyPrefix, 0) == 0 && b2 == otherBody) ||
          (b2.rfind(bodyPrefix, 0) == 0 && b1 == otherBody))
        return true;
    }
    return false;
  }

  static mjModel* model_;
  DataPtr data_;
};
mjModel* Pr2Model::model_ = nullptr;
// Lower-case suite names so `ctest -R pr2` selects these tests.
using pr2_model = Pr2Model;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n  " + x;
  return s;
}

TEST_F(pr2_model, ArmJointLimitsMatchFactSheet) {
  struct Limit {
    const char* joint;
    double lo, hi;
  };
  const Limit limits[] = {
      {"r_shoulder_pan_joint", -2.2853981634, 0.714601836603},
      {"l_shoulder_pan_joint", -0.714601836603, 2.2853981634},
      {"r_shoulder_lift_joint", -0.5236, 1.3963},
      {"l_shoulder_lift_joint", -0.5236, 1.3963},
      {"r_upper_arm_roll_joint", -3.9, 0.8},
      {"l_upper_arm_roll_joint", -0.8, 3.9},
      {"r_elbow_flex_joint", -2.3213, 0.0},
      {"l_elbow_flex_joint", -2.3213, 0.0},
      {"r_wrist_flex_joint", -2.18, 0.0},
      {"l_wrist_flex_joint", -2.18, 0.0},
      {"torso_lift_joint", 0.0, 0.33},
      {"head_pan_joint", -3.007, 3.007},
      {"head_tilt_joint", -0.471238, 1.39626},
  };
  for (const Limit& l : limits) {
    const int j = id(mjOBJ_JOINT, l.joint);
    ASSERT_GE(j, 0);
    EXPECT_TRUE(m()->jnt_limited[j]) << l.joint;
    EXPECT_NEAR(m()->jnt_range[2 * j], l.lo, 1e-9) << l.joint;
    EXPECT_NEAR(m()->jnt_range[2 * j + 1], l.hi, 1e-9) << l.joint;
  }
  for (const char* s : {"r", "l"})
    for (const char* c : {"_forearm_roll_joint", "_wrist_roll_joint"}) {
      const int j = id(mjOBJ_JOINT, std::string(s) + c);
      ASSERT_GE(j, 0);
      EXPECT_FALSE(m()->jnt_limited[j]) << s << c << " must be continuous";
      EXPECT_EQ(m()->jnt_type[j], mjJNT_HINGE);
    }
  EXPECT_EQ(m()->jnt_type[id(mjOBJ_JOINT, "torso_lift_joint")], mjJNT_SLIDE);
}

TEST_F(pr2_model, JointAxesAndDampingFollowTheUrdf) {
  const auto axis = [&](const std::string& j) {
    const int i = id(mjOBJ_JOINT, j);
    return Eigen::Vector3d(m()->jnt_axis[3 * i], m()->jnt_axis[3 * i + 1], m()->jnt_axis[3 * i + 2]);
  };
  for (const char* s : {"r", "l"}) {
    const std::string p = s;
    EXPECT_TRUE(axis(p + "_shoulder_pan_joint").isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_TRUE(axis(p + "_shoulder_lift_joint").isApprox(Eigen::Vector3d::UnitY()));
    EXPECT_TRUE(axis(p + "_upper_arm_roll_joint").isApprox(Eigen::Vector3d::UnitX()));
    EXPECT_TRUE(axis(p + "_elbow_flex_joint").isApprox(Eigen::Vector3d::UnitY()));
    EXPECT_TRUE(axis(p + "_gripper_r_finger_joint").isApprox(-Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(m()->dof_damping[m()->jnt_dofadr[id(mjOBJ_JOINT, p + "_shoulder_pan_joint")]], 10.0, 1e-12);
    EXPECT_NEAR(m()->dof_armature[m()->jnt_dofadr[id(mjOBJ_JOINT, p + "_elbow_flex_joint")]], 0.01, 1e-12);
  }
  EXPECT_EQ(m()->nq, 1 + 2 + 14 + 8) << "torso, head pan/tilt, 2x7 arm, 2x4 finger joints";
}

TEST_F(pr2_model, ToolSitesSitOnThePalm) {
  for (const char* s : {"r", "l"}) {
    const int site = id(mjOBJ_SITE, std::string(s) + "_gripper_tool_frame");
    ASSERT_GE(site, 0);
    EXPECT_EQ(m()->site_bodyid[site], id(mjOBJ_BODY, std::string(s) + "_gripper_palm_link"));
    EXPECT_NEAR(m()->site_pos[3 * site], 0.18, 1e-12);
    EXPECT_NEAR(m()->site_pos[3 * site + 1], 0.0, 1e-12);
    EXPECT_NEAR(m()->site_pos[3 * site + 2], 0.0, 1e-12);
    EXPECT_NEAR(m()->site_quat[4 * site], 1.0, 1e-12);
  }
}

TEST_F(pr2_model, SixteenPositionActuators) {
  ASSERT_EQ(m()->nu, 16);
  std::set<std::string> names;
  for (const char* s : {"r", "l"}) {
    const std::string p = s;
    std::vector<std::pair<std::string, std::string>> expected;
    for (const char* j : kArm) expected.push_back({p + "_" + j, p + "_" + j + "_joint"});
    expected.push_back({p + "_gripper", p + "_gripper_l_finger_joint"});
    for (const auto& [act, joint] : expected) {
      const int a = id(mjOBJ_ACTUATOR, act);
      ASSERT_GE(a, 0);
      names.insert(act);
      const int j = id(mjOBJ_JOINT, joint);
      EXPECT_EQ(m()->actuator_trntype[a], mjTRN_JOINT) << act;
      EXPECT_EQ(m()->actuator_trnid[2 * a], j) << act;
      EXPECT_EQ(m()->actuator_biastype[a], mjBIAS_AFFINE) << act;
      const double kp = m()->actuator_gainprm[mjNGAIN * a];
      EXPECT_GT(kp, 0) << act;
      EXPECT_DOUBLE_EQ(m()->actuator_biasprm[mjNBIAS * a + 1], -kp) << act;
      EXPECT_LE(m()->actuator_biasprm[mjNBIAS * a + 2], 0) << act;
      EXPECT_TRUE(m()->actuator_forcelimited[a]) << act;
      if (m()->jnt_limited[j]) {
        EXPECT_TRUE(m()->actuator_ctrllimited[a]) << act;
        EXPECT_DOUBLE_EQ(m()->actuator_ctrlrange[2 * a], m()->jnt_range[2 * j]) << act;
        EXPECT_DOUBLE_EQ(m()->actuator_ctrlrange[2 * a + 1], m()->jnt_range[2 * j + 1]) << act;
      } else {
        EXPECT_FALSE(m()->actuator_ctrllimited[a]) << act;
      }
    }
    const int g = id(mjOBJ_ACTUATOR, p + "_gripper");
    EXPECT_DOUBLE_EQ(m()->actuator_ctrlrange[2 * g + 1], 0.548);
  }
  EXPECT_EQ(names.size(), 16u);
}

TEST_F(pr2_model, FingerJointsAreCoupledToTheDrivenFinger) {
  int found = 0;
  for (const char* s : {"r", "l"}) {
    const std::string p = s;
    const int master = id(mjOBJ_JOINT, p + "_gripper_l_finger_joint");
    for (const char* f : {"_gripper_r_finger_joint", "_gripper_l_finger_tip_joint",
                          "_gripper_r_finger_tip_joint"}) {
      const int j = id(mjOBJ_JOINT, p + f);
      bool ok = false;
      for (int e = 0; e < m()->neq; ++e) {
        if (m()->eq_type[e] != mjEQ_JOINT || m()->eq_obj1id[e] != j) continue;
        EXPECT_EQ(m()->eq_obj2id[e], master);
        const mjtNum* poly = m()->eq_data + mjNEQDATA * e;
        EXPECT_DOUBLE_EQ(poly[0], 0);
        EXPECT_DOUBLE_EQ(poly[1], 1);
        EXPECT_DOUBLE_EQ(poly[2], 0);
        EXPECT_TRUE(m()->eq_active[e]);
        ok = true;
      }
      EXPECT_TRUE(ok) << p + f << " has no joint equality";
      found += ok;
    }
  }
  EXPECT_EQ(found, 6);
}

TEST_F(pr2_model, ArmMassFromShoulderLiftOutward) {
  for (const char* s : {"r", "l"}) {
    const int b = id(mjOBJ_BODY, std::string(s) + "_shoulder_lift_link");
    EXPECT_NEAR(m()->body_subtreemass[b], 15.2, 0.05) << s;
    const int pan = id(mjOBJ_BODY, std::string(s) + "_shoulder_pan_link");
    EXPECT_NEAR(m()->body_mass[pan], 25.799322, 1e-9);
  }
  EXPECT_NEAR(m()->body_mass[id(mjOBJ_BODY, "base_link")], 116.0, 1e-9);
}

TEST_F(pr2_model, NoSelfContactAtZeroPose) {
  mj_resetData(m(), d());
  const auto p = penetrations();
  EXPECT_TRUE(p.empty()) << join(p);
}

TEST_F(pr2_model, NoSelfContactWhenTucked) {
  setArm("r", kRTucked);
  setArm("l", kLTucked);
  const auto p = penetrations();
  EXPECT_TRUE(p.empty()) << join(p);
}

TEST_F(pr2_model, NoSelfContactWhenUntucked) {
  setArm("r", kRUntucked);
  setArm("l", kLUntucked);
  auto p = penetrations();
  EXPECT_TRUE(p.empty()) << join(p);
  // ... also with the grippers fully open and the torso fully up.
  setGripper("r", 0.548);
  setGripper("l", 0.548);
  setJoint("torso_lift_joint", 0.33);
  p = penetrations();
  EXPECT_TRUE(p.empty()) << join(p);
}

TEST_F(pr2_model, RealSelfCollisionsAreDetected) {
  // Right arm folded up and swept inward: the hand hits the torso's shoulder plate.
  setArm("r", {0, -0.52, 0, -2.3, 0, 0, 0});
  EXPECT_TRUE(touches("r_", "torso_lift_link")) << "right forearm/hand into the torso";
  // Right arm hanging straight down: the forearm goes into the base.
  mj_resetData(m(), d());
  setArm("r", {0, 1.39, 0, 0, 0, 0, 0});
  EXPECT_TRUE(touches("r_forearm", "base_link"));
  // Both arms panned fully inward: they cross in front of the robot.
  mj_resetData(m(), d());
  setArm("r", {0.7, 0, 0, 0, 0, 0, 0});
  setArm("l", {-0.7, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(touches("r_", "l_upper_arm_link") || touches("r_", "l_elbow_flex_link"));
}

// --- The wrist end of the forearm -----------------------------------------------------------
// The forearm body cylinder ends at x 0.25 and the wrist-flex cylinder starts at x 0.281 on the arm
// axis. Between them a 12 mm ring tube (a sphere of radius 6 mm) on the axis touched nothing for
// x 0.256 ... 0.275. Two geoms close that hole: `<s>_forearm_link_wrist_collision` (cylinder) and
// `<s>_forearm_link_wrist_sides_collision` (box). They fill only the part of the section that the
// hand never reaches, so the hand folds exactly as far as before.

bool isHandGeom(const mjModel* m, int g, const std::string& side) {
  return std::string(mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g])).rfind(side + "_gripper", 0) == 0;
}
bool isWristEndGeom(const mjModel* m, int g, const std::string& side) {
  const char* n = mj_id2name(m, mjOBJ_GEOM, g);
  return n && std::string(n).rfind(side + "_forearm_link_wrist", 0) == 0;
}

TEST_F(pr2_model, ForearmWristEndStopsARingTube) {
  const tangle::sim::ModelPtr pm = tangle::sim::loadModelWithExtras(
      tangle::sim::sourcePath("models/pr2/pr2.xml"),
      "    <body name=\"probe\" mocap=\"true\" pos=\"0 0 -5\">\n"
      "      <geom name=\"probe\" type=\"sphere\" size=\"0.006\" contype=\"1\" conaffinity=\"1\"/>\n"
      "    </body>\n",
      "probe");
  const mjModel* pmm = pm.get();
  const DataPtr pd = tangle::sim::makeData(pmm);
  const int probe = mj_name2id(pmm, mjOBJ_GEOM, "probe");
  const int mocap = pmm->body_mocapid[mj_name2id(pmm, mjOBJ_BODY, "probe")];
  ASSERT_GE(probe, 0);
  ASSERT_GE(mocap, 0);
  const auto set = [&](const std::string& joint, double q) {
    pd->qpos[pmm->jnt_qposadr[mj_name2id(pmm, mjOBJ_JOINT, joint.c_str())]] = q;
  };
  // Probe centres in the forearm frame: on the axis over the whole former hole, and below or beside
  // the axis where the real forearm is and the hand never comes.
  std::vector<Eigen::Vector3d> points;
  for (double x = 0.25; x <= 0.30001; x += 0.005) points.emplace_back(x, 0, 0);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.27, 0, 0.004), Eigen::Vector3d(0.27, 0, -0.03),
                                   Eigen::Vector3d(0.265, 0.035, -0.01), Eigen::Vector3d(0.265, -0.035, -0.01),
                                   Eigen::Vector3d(0.30, 0.03, -0.02), Eigen::Vector3d(0.31, 0, -0.045)})
    points.push_back(p);
  for (const char* s : {"r", "l"}) {
    const std::string side = s;
    const int forearm = mj_name2id(pmm, mjOBJ_BODY, (side + "_forearm_link").c_str());
    for (const ArmPose* pose : {&kZero, side == "r" ? &kRUntucked : &kLUntucked}) {
      mj_resetData(pmm, pd.get());
      for (std::size_t i = 0; i < kArm.size(); ++i) set(side + "_" + kArm[i] + "_joint", (*pose)[i]);
      mj_kinematics(pmm, pd.get());
      const Eigen::Vector3d origin = Eigen::Map<const Eigen::Vector3d>(pd->xpos + 3 * forearm);
      const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(pd->xmat + 9 * forearm);
      for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d w = origin + R * p;
        mju_copy3(pd->mocap_pos + 3 * mocap, w.data());
        mj_kinematics(pmm, pd.get());
        mj_collision(pmm, pd.get());
        bool hit = false;
        for (int c = 0; c < pd->ncon; ++c) {
          const mjContact& con = pd->contact[c];
          if (con.dist >= 0 || (con.geom1 != probe && con.geom2 != probe)) continue;
          hit = hit || pmm->geom_bodyid[con.geom1 == probe ? con.geom2 : con.geom1] == forearm;
        }
        EXPECT_TRUE(hit) << side << " forearm: a 12 mm tube at forearm-frame (" << p.transpose()
                         << ") touches no forearm geom";
      }
    }
  }
}

TEST_F(pr2_model, PalmFoldsFlatAgainstTheForearm) {
  // The hard limit wrist_flex = -2.18 with the palm flat (wrist_roll 0 or pi), grippers closed or
  // open: the hand touches no forearm geom.
  for (const char* s : {"r", "l"})
    for (double roll : {0.0, M_PI})
      for (double grip : {0.0, 0.548}) {
        mj_resetData(m(), d());
        setJoint(std::string(s) + "_wrist_flex_joint", -2.18);
        setJoint(std::string(s) + "_wrist_roll_joint", roll);
        setGripper(s, grip);
        EXPECT_FALSE(touches(std::string(s) + "_gripper", std::string(s) + "_forearm_link"))
            << s << " roll " << roll << " grip " << grip;
      }
}

TEST_F(pr2_model, WristEndGeomsNeverStopTheFold) {
  // At 8 wrist rolls, closed and open, the wrist is flexed from 0 to the hard limit -2.18. At
  // oblique rolls the palm box already reaches the end of the forearm body cylinder before -2.18
  // (at -1.83 for roll 60 deg; a known limit, README). Until that happens, the hand must stay at
  // least 2.5 mm from the wrist-end geoms (measured: 2.97 mm), so they take no fold range away,
  // not even under the 3 mm transit clearance. A private copy carries a 2.5 mm margin on them, so
  // every closer approach shows up as a contact.
  const tangle::sim::ModelPtr mc(mj_copyModel(nullptr, m()));
  constexpr double kNeed = 0.0025;
  for (int g = 0; g < mc->ngeom; ++g)
    if (isWristEndGeom(mc.get(), g, "r") || isWristEndGeom(mc.get(), g, "l")) mc->geom_margin[g] = kNeed;
  const DataPtr dc = tangle::sim::makeData(mc.get());
  const auto set = [&](const std::string& joint, double q) {
    dc->qpos[mc->jnt_qposadr[mj_name2id(mc.get(), mjOBJ_JOINT, joint.c_str())]] = q;
  };
  int checkedGeoms = 0;
  for (int g = 0; g < mc->ngeom; ++g) checkedGeoms += isWristEndGeom(mc.get(), g, "r") + isWristEndGeom(mc.get(), g, "l");
  EXPECT_EQ(checkedGeoms, 4) << "two wrist-end geoms per forearm";
  for (const char* s : {"r", "l"}) {
    const std::string side = s;
    const int body = mj_name2id(mc.get(), mjOBJ_GEOM, (side + "_forearm_link_collision").c_str());
    ASSERT_GE(body, 0);
    for (int k = 0; k < 8; ++k)
      for (double grip : {0.0, 0.548}) {
        double reached = 0;
        for (int i = 0; i <= 218; ++i) {
          const double flex = -0.01 * i;
          mj_resetData(mc.get(), dc.get());
          set(side + "_wrist_flex_joint", flex);
          set(side + "_wrist_roll_joint", k * M_PI / 4);
          for (const char* f : {"_gripper_l_finger_joint", "_gripper_r_finger_joint",
                                "_gripper_l_finger_tip_joint", "_gripper_r_finger_tip_joint"})
            set(side + f, grip);
          mj_kinematics(mc.get(), dc.get());
          mj_collision(mc.get(), dc.get());
          bool bodyHit = false;
          double nearest = 1;
          for (int c = 0; c < dc->ncon; ++c) {
            const mjContact& con = dc->contact[c];
            const bool h1 = isHandGeom(mc.get(), con.geom1, side), h2 = isHandGeom(mc.get(), con.geom2, side);
            if (h1 == h2) continue;
            const int other = h1 ? con.geom2 : con.geom1;
            if (other == body && con.dist < 0) bodyHit = true;
            if (isWristEndGeom(mc.get(), other, side)) nearest = std::min(nearest, con.dist);
          }
          if (bodyHit) break;  // the body cylinder stops the hand here, as it did before
          EXPECT_GE(nearest, kNeed) << side << " roll " << k * 45 << " deg, grip " << grip << ", flex " << flex;
          reached = flex;
        }
        if (k % 4 == 0) EXPECT_NEAR(reached, -2.18, 1e-9) << side << " palm flat: the full fold";
        else EXPECT_LT(reached, -1.8) << side << " roll " << k * 45 << " deg";
      }
  }
}

// Distance between the inner faces of the two fingertip pads, measured from the compiled geoms
// along the palm y axis.
double padGap(const mjModel* m, const mjData* d, const std::string& side) {
  const auto face = [&](const std::string& geom, double sign) {
    const int g = mj_name2id(m, mjOBJ_GEOM, geom.c_str());
    EXPECT_GE(g, 0) << geom;
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
    Eigen::Map<const Eigen::Vector3d> c(d->geom_xpos + 3 * g);
    // The inner face is the one facing the other finger: -y for the l tip, +y for the r tip.
    return Eigen::Vector3d(c + R.col(1) * (sign * m->geom_size[3 * g + 1]));
  };
  const int palm = mj_name2id(m, mjOBJ_BODY, (side + "_gripper_palm_link").c_str());
  Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> P(d->xmat + 9 * palm);
  const Eigen::Vector3d l = face(side + "_gripper_l_finger_tip_pad", -1);
  const Eigen::Vector3d r = face(side + "_gripper_r_finger_tip_pad", +1);
  return (l - r).dot(P.col(1));
}

TEST_F(pr2_model, GripperOpensToNineCentimetres) {
  for (const char* s : {"r", "l"}) {
    mj_resetData(m(), d());
    setArm(s, kZero);
    setGripper(s, 0.548);
    mj_kinematics(m(), d());
    EXPECT_NEAR(padGap(m(), d(), s), 0.09, 0.003) << s << " open";
    setGripper(s, 0.0);
    mj_kinematics(m(), d());
    EXPECT_NEAR(padGap(m(), d(), s), 0.0, 0.003) << s << " closed";
    // Monotonic in between, and the pads stay parallel to the palm x axis.
    double last = -1;
    for (double th = 0; th <= 0.5481; th += 0.0548) {
      setGripper(s, th);
      mj_kinematics(m(), d());
      const double g = padGap(m(), d(), s);
      EXPECT_GT(g, last);
      last = g;
      const int pad = mj_name2id(m(), mjOBJ_GEOM, (std::string(s) + "_gripper_l_finger_tip_pad").c_str());
      const int palm = mj_name2id(m(), mjOBJ_BODY, (std::string(s) + "_gripper_palm_link").c_str());
      const Eigen::Vector3d padX(d()->geom_xmat[9 * pad], d()->geom_xmat[9 * pad + 3],
                                 d()->geom_xmat[9 * pad + 6]);
      const Eigen::Vector3d palmX(d()->xmat[9 * palm], d()->xmat[9 * palm + 3], d()->xmat[9 * palm + 6]);
      EXPECT_NEAR(padX.dot(palmX), 1.0, 1e-9);
    }
  }
}

TEST_F(pr2_model, GripperActuatorClosesAndOpensTheFingers) {
  // Dynamics smoke test: the coupled fingers follow the gripper actuator.
  mj_resetData(m(), d());
  const int a = id(mjOBJ_ACTUATOR, "r_gripper");
  d()->ctrl[a] = 0.4;
  for (int i = 0; i < 1500; ++i) {
    // Hold everything else by gravity compensation; only the finger moves.
    mj_forward(m(), d());
    for (int k = 0; k < m()->nv; ++k) d()->qfrc_applied[k] = d()->qfrc_bias[k];
    mj_step(m(), d());
  }
  const auto q = [&](const char* j) { return d()->qpos[m()->jnt_qposadr[id(mjOBJ_JOINT, j)]]; };
  EXPECT_NEAR(q("r_gripper_l_finger_joint"), 0.4, 0.02);
  EXPECT_NEAR(q("r_gripper_r_finger_joint"), q("r_gripper_l_finger_joint"), 0.01);
  EXPECT_NEAR(q("r_gripper_l_finger_tip_joint"), q("r_gripper_l_finger_joint"), 0.01);
  EXPECT_NEAR(q("r_gripper_r_finger_tip_joint"), q("r_gripper_l_finger_joint"), 0.01);
}

}  // namespace
