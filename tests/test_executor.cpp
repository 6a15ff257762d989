// Physics playback of plans (exec/executor) and the plan.json reader (plan/plan).
//
// The plan played here is synthesised with MuJoCo on models/scene.xml, as a planner would make
// it: right-arm damped-least-squares IK to a grasp of the ring's near-side tube (the side away
// from its gap) at its default fixture pose, a straight 10 cm approach, fingers closed to
// 0.5 mm clearance per side, a grasp event, then the ring pulled 2 cm towards the robot and
// lifted 1 cm (the ring hangs through hole_a around the card's top rim: lifting more than
// ~1.5 cm would hit the rim, so the motion is mostly a pull), held, put back, released,
// retreat and back to the start pose. Samples obey the contract's step limits; the plan's ring
// is the tool pose times the grasp's relative pose, computed by forward kinematics.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/error.hpp"
#include "exec/executor.hpp"
#include "plan/plan.hpp"
#include "sim/world.hpp"

namespace fs = std::filesystem;
using namespace tangle::sim;
using namespace tangle::plan;
using namespace tangle::exec;
using nlohmann::json;
using tangle::InputError;

namespace {

const std::string kScene = std::string(TANGLE_SOURCE_DIR) + "/models/scene.xml";
const std::string kFixtures = std::string(TANGLE_SOURCE_DIR) + "/tests/fixtures/exec";

Pose sitePose(const mjData* d, int site) {
  mjtNum q[4];
  mju_mat2Quat(q, d->site_xmat + 9 * site);
  return Pose::fromMujoco(d->site_xpos + 3 * site, q);
}

// Builds a plan sample by sample from the model's kinematics.
class PlanBuilder {
 public:
  PlanBuilder() : model_(loadModel(kScene)), data_(makeData(model_.get())) {
    m_ = model_.get();
    d_ = data_.get();
    mj_resetDataKeyframe(m_, d_, mj_name2id(m_, mjOBJ_KEY, "home"));
    mj_forward(m_, d_);
    plan_.problem = "SyntheticGraspLift";
    plan_.scenario = "tests/test_executor.cpp";
    plan_.strategy = "synthetic";
    plan_.joints = planJointNames();
    for (const std::string& n : plan_.joints) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, n.c_str());
      qadr_.push_back(m_->jnt_qposadr[j]);
      dof_.push_back(m_->jnt_dofadr[j]);
      jnt_.push_back(j);
      q_.push_back(d_->qpos[m_->jnt_qposadr[j]]);
    }
    site_ = mj_name2id(m_, mjOBJ_SITE, "r_gripper_tool_frame");
    const int ring = mj_name2id(m_, mjOBJ_BODY, "ring");
    ring_ = Pose::fromMujoco(d_->xpos + 3 * ring, d_->xquat + 4 * ring);
    plan_.startRing = plan_.goalRing = ring_;
    sample("approach");
  }

  const mjModel* model() const { return m_; }
  const std::vector<double>& q() const { return q_; }
  const Pose& ring() const { return ring_; }

  Pose tool(const std::vector<double>& q) {
    for (size_t k = 0; k < q.size(); ++k) d_->qpos[qadr_[k]] = q[k];
    mj_kinematics(m_, d_);
    return sitePose(d_, site_);
  }

  // Damped least squares on the 7 right-arm joints, seeded (and, with `posture`, first pulled
  // towards) q; returns the residual (m + rad).
  double ik(const Pose& target, std::vector<double>& q, bool posture = false) {
    if (posture) ikSteps(target, q, 0.1, 300);
    return ikSteps(target, q, 0.0, 500);
  }

  double ikSteps(const Pose& target, std::vector<double>& q, double pull, int iterations) {
    const std::vector<double> rest = q;
    double res = 0;
    for (int it = 0; it < iterations; ++it) {
      for (size_t k = 0; k < q.size(); ++k) d_->qpos[qadr_[k]] = q[k];
      mj_kinematics(m_, d_);
      mj_comPos(m_, d_);
      const Pose cur = sitePose(d_, site_);
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = target.p - cur.p;
      const Eigen::AngleAxisd aa(target.q * cur.q.conjugate());
      e.tail<3>() = aa.axis() * aa.angle();
      res = e.head<3>().norm() + e.tail<3>().norm();
      if (pull == 0 && res < 1e-9) break;
      std::vector<mjtNum> jp(3 * static_cast<size_t>(m_->nv)), jr(3 * static_cast<size_t>(m_->nv));
      mj_jacSite(m_, d_, jp.data(), jr.data(), site_);
      Eigen::Matrix<double, 6, 7> J;
      for (int c = 0; c < 7; ++c)
        for (int r = 0; r < 3; ++r) {
          J(r, c) = jp[static_cast<size_t>(r * m_->nv + dof_[static_cast<size_t>(c)])];
          J(r + 3, c) = jr[static_cast<size_t>(r * m_->nv + dof_[static_cast<size_t>(c)])];
        }
      // Damped pseudo-inverse, plus a null-space pull towards the seed posture (keeps the
      // redundant 7th dof away from the joint limits).
      const double lambda = 1e-3;
      const Eigen::Matrix<double, 7, 6> Jp =
          J.transpose() * (J * J.transpose() + lambda * Eigen::Matrix<double, 6, 6>::Identity()).inverse();
      Eigen::Matrix<double, 7, 1> toRest;
      for (int c = 0; c < 7; ++c) toRest[c] = rest[static_cast<size_t>(c)] - q[static_cast<size_t>(c)];
      const Eigen::Matrix<double, 7, 1> dq =
          Jp * e + (Eigen::Matrix<double, 7, 7>::Identity() - Jp * J) * (pull * toRest);
      for (int c = 0; c < 7; ++c) {
        double v = q[static_cast<size_t>(c)] + std::clamp(dq[c], -0.2, 0.2);
        const int j = jnt_[static_cast<size_t>(c)];
        if (m_->jnt_limited[j]) v = std::clamp(v, m_->jnt_range[2 * j] + 1e-3, m_->jnt_range[2 * j + 1] - 1e-3);
        q[static_cast<size_t>(c)] = v;
      }
    }
    return res;
  }

  // Right-gripper opening at which the pads are `gap` apart (bisection on the pad boxes).
  double fingerForGap(double gap) {
    const int palm = mj_name2id(m_, mjOBJ_BODY, "r_gripper_palm_link");
    const int pads[2] = {mj_name2id(m_, mjOBJ_GEOM, "r_gripper_l_finger_tip_pad"),
                         mj_name2id(m_, mjOBJ_GEOM, "r_gripper_r_finger_tip_pad")};
    auto gapAt = [&](double th) {
      std::vector<double> q = q_;
      for (int k = 14; k < 18; ++k) q[static_cast<size_t>(k)] = th;
      tool(q);
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rp(d_->xmat + 9 * palm);
      double lo[2], hi[2];
      for (int i = 0; i < 2; ++i) {
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rg(d_->geom_xmat + 9 * pads[i]);
        const Eigen::Vector3d c = Rp.transpose() * (Eigen::Vector3d(d_->geom_xpos + 3 * pads[i]) -
                                                    Eigen::Vector3d(d_->xpos + 3 * palm));
        const Eigen::Matrix3d R = Rp.transpose() * Rg;
        double ext = 0;
        for (int a = 0; a < 3; ++a) ext += std::abs(R(1, a)) * m_->geom_size[3 * pads[i] + a];
        lo[i] = c.y() - ext;
        hi[i] = c.y() + ext;
      }
      return std::max(lo[0], lo[1]) - std::min(hi[0], hi[1]);
    };
    double a = 0, b = 0.548;
    for (int i = 0; i < 60; ++i) (gapAt(0.5 * (a + b)) < gap ? a : b) = 0.5 * (a + b);
    return 0.5 * (a + b);
  }

  // Moves linearly in joint space to `target`, densified to the contract's step limits; the
  // ring follows the tool while held.
  void moveTo(const std::vector<double>& target, const std::string& phase, double jointSpeed = 0.5) {
    const std::vector<double> from = q_;
    double dq = 0;
    for (size_t k = 0; k < q_.size(); ++k) dq = std::max(dq, std::abs(target[k] - from[k]));
    const Pose r0 = ring_, r1 = held_ ? tool(target) * grip_ : ring_;
    const double dp = (r1.p - r0.p).norm(), da = angleBetween(r0.q, r1.q);
    const int n = std::max(1, static_cast<int>(std::ceil(std::max({dq / 0.018, dp / 0.0018, da / 0.018}))));
    const double dt = std::max({dq / n / jointSpeed, dp / n / 0.04, 0.01});
    for (int i = 1; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      for (size_t k = 0; k < q_.size(); ++k) q_[k] = from[k] + u * (target[k] - from[k]);
      t_ += dt;
      if (held_) ring_ = tool(q_) * grip_;
      sample(phase);
    }
  }

  // Straight tool line (fixed orientation) in IK steps of <= 2 mm.
  void line(const Eigen::Vector3d& to, const std::string& phase) {
    const Pose start = tool(q_);
    const int n = std::max(1, static_cast<int>(std::ceil((to - start.p).norm() / 0.002)));
    for (int i = 1; i <= n; ++i) {
      Pose target = start;
      target.p = start.p + (to - start.p) * (static_cast<double>(i) / n);
      std::vector<double> q = q_;
      EXPECT_LT(ik(target, q), 1e-5) << "IK failed on a line step";
      moveTo(q, phase);
    }
  }

  void fingers(double theta, const std::string& phase) {
    std::vector<double> q = q_;
    for (int k = 14; k < 18; ++k) q[static_cast<size_t>(k)] = theta;
    moveTo(q, phase, 0.4);
  }

  void hold(double seconds, const std::string& phase) {
    const int n = std::max(1, static_cast<int>(std::ceil(seconds / 0.1)));
    for (int i = 0; i < n; ++i) {
      t_ += seconds / n;
      sample(phase);
    }
  }

  void grasp() {
    grip_ = tool(q_).inverse() * ring_;
    held_ = true;
    plan_.events.push_back({t_, EventType::Grasp, Arm::Right, 7, "synthetic-near-side"});
    plan_.samples.back().holder = Holder::Right;
  }
  void release() {
    held_ = false;
    plan_.events.push_back({t_, EventType::Release, Arm::Right, 7, "synthetic-near-side"});
  }

  Plan finish() {
    plan_.goalRing = ring_;
    return plan_;
  }

 private:
  void sample(const std::string& phase) {
    plan_.samples.push_back({t_, q_, ring_, held_ ? Holder::Right : Holder::None, parseName<Phase>(phase, "test", "phase")});
  }

  ModelPtr model_;
  DataPtr data_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  Plan plan_;
  std::vector<int> qadr_, dof_, jnt_;
  std::vector<double> q_;
  int site_ = -1;
  Pose ring_, grip_;
  bool held_ = false;
  double t_ = 0;
};

// The grasp-lift-return plan described at the top of the file.
Plan graspLiftPlan() {
  PlanBuilder b;
  const Pose ring = b.ring();
  // Grasp the tube 45 deg above the ring's near side (ring frame: the gap is at +x), palm x
  // pointing at the ring's centre (approach), palm y along the ring's normal (the fingers close
  // across the tube), palm z along the tube; the palm is upside down (rotated pi about x), the
  // posture the right arm reaches with the most margin to its limits.
  const double phi = 0.785;
  // (In scene.xml the ring's plane is the world x-z plane and its gap faces +x.)
  const Eigen::Vector3d grasp = ring.p + 0.08 * Eigen::Vector3d(-std::cos(phi), 0, std::sin(phi));
  Pose target;
  target.p = grasp;
  target.q = axisAngle(Eigen::Vector3d(0, 1, 0), phi) * axisAngle(Eigen::Vector3d(1, 0, 0), M_PI);
  std::vector<double> qGrasp = b.q();
  const double seed[7] = {-0.3, 0.0, -1.2, -1.4, -1.5, -1.5, 1.0};
  for (int k = 0; k < 7; ++k) qGrasp[static_cast<size_t>(k)] = seed[k];
  EXPECT_LT(b.ik(target, qGrasp, true), 1e-6);
  Pose pre = target;
  pre.p = grasp - 0.07 * (target.q * Eigen::Vector3d::UnitX());
  std::vector<double> qPre = qGrasp;
  EXPECT_LT(b.ik(pre, qPre), 1e-6);
  const double open = 0.45, closed = b.fingerForGap(0.013);
  for (int k = 14; k < 18; ++k) qPre[static_cast<size_t>(k)] = open;

  b.moveTo(qPre, "approach");
  b.line(grasp, "approach");
  b.fingers(closed, "grasp");
  b.grasp();
  b.hold(0.2, "ring");
  b.line(grasp + Eigen::Vector3d(-0.02, 0, 0.01), "ring");
  b.hold(0.5, "ring");
  b.line(grasp, "ring");
  b.hold(0.2, "ring");
  b.release();
  b.fingers(open, "release");
  b.line(pre.p, "retreat");
  std::vector<double> home = b.q();
  PlanBuilder fresh;
  home = fresh.q();
  b.moveTo(home, "rest");
  return b.finish();
}

const Plan& cachedPlan() {
  static const Plan p = graspLiftPlan();
  return p;
}

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tangle_test_exec_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A run folder as `tangle solve` writes it: scene.xml (mj_saveLastXML) and plan.json.
void writeRunDir(const fs::path& dir, const Plan& plan) {
  ModelPtr m = loadModel(kScene);
  char err[512] = "";
  ASSERT_TRUE(mj_saveLastXML((dir / "scene.xml").c_str(), m.get(), err, sizeof err)) << err;
  writePlan((dir / "plan.json").string(), plan);
}

int runTangle(const std::string& args, std::string* out = nullptr) {
  const fs::path log = fs::temp_directory_path() / ("tangle_test_exec_" + std::to_string(::getpid()) + ".out");
  const std::string cmd = std::string("'") + TANGLE_BINARY + "' " + args + " >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  if (out) {
    std::ifstream f(log);
    *out = std::string(std::istreambuf_iterator<char>(f), {});
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void printResult(const ExecutionResult& r) {
  std::printf("  passed %d, final ring %.3f mm / %.5f rad, penetration %.3f mm (%s), ring deviation %.3f mm / "
              "%.5f rad, %.2f s simulated in %.2f s\n",
              r.passed, r.finalPositionError * 1e3, r.finalAngleError, r.maxPenetration * 1e3,
              r.penetrationPair.c_str(), r.ringDeviation * 1e3, r.ringDeviationAngle, r.simTime, r.wallTime);
  for (const auto& g : r.tracking)
    std::printf("  tracking %-14s max %.5f rad (%s at %.2f s), rms %.5f rad\n", g.group.c_str(), g.maxError,
                g.worstJoint.c_str(), g.worstTime, g.rmsError);
  for (const auto& [k, v] : r.penetrationByCategory) std::printf("  penetration %s %.3f mm\n", k.c_str(), v * 1e3);
  std::printf("  grasp %s, grip penetration %.3f mm at %.3f s (%s), final speed %.3f mm/s\n", r.graspMode.c_str(),
              r.gripPenetration * 1e3, r.gripPenetrationTime, r.gripPenetrationPair.c_str(), r.finalSpeed * 1e3);
  for (const auto& h : r.holds)
    std::printf("  hold %s grasp %d at %.3f s (waited %.3f s, stood %d) until %.3f s: slip %.3f mm / %.5f rad, grip %.3f mm\n",
                h.arm.c_str(), h.grasp, h.tGrasp, h.gripSeconds, h.gripStood, h.tRelease, h.maxSlip * 1e3,
                h.maxSlipAngle, h.gripDepth * 1e3);
  for (const std::string& s : r.reasons) std::printf("  reason: %s\n", s.c_str());
}

json minimalPlanJson() {
  std::ifstream f(kFixtures + "/minimal_plan.json");
  return json::parse(f);
}

// Expects parsePlan(j) to throw an InputError naming `field`.
void expectFieldError(const json& j, const std::string& field, const std::string& reasonPart = "") {
  try {
    parsePlan(j, "plan.json");
    ADD_FAILURE() << "no error, expected one at " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.where(), "plan.json");
    if (!reasonPart.empty()) {
      EXPECT_NE(std::string(e.what()).find(reasonPart), std::string::npos) << e.what();
    }
  }
}

}  // namespace

TEST(planReader, SynthesisedPlanRoundTripsThroughJson) {
  const Plan& p = cachedPlan();
  ASSERT_GT(p.samples.size(), 100u);
  ASSERT_EQ(p.events.size(), 2u);
  const fs::path dir = tempDir("roundtrip");
  writePlan((dir / "plan.json").string(), p);
  const Plan q = readPlan((dir / "plan.json").string());  // includes the step-limit checks
  EXPECT_EQ(q.joints, p.joints);
  ASSERT_EQ(q.samples.size(), p.samples.size());
  for (size_t i = 0; i < p.samples.size(); i += 37) {
    EXPECT_EQ(q.samples[i].q, p.samples[i].q);
    EXPECT_EQ(q.samples[i].holder, p.samples[i].holder);
    EXPECT_NEAR((q.samples[i].ring.p - p.samples[i].ring.p).norm(), 0.0, 1e-15);
  }
  EXPECT_EQ(q.events[0].type, EventType::Grasp);
  EXPECT_EQ(q.events[1].type, EventType::Release);
}

// A replanned plan starts where execution stood: held by the right gripper (its grasp 7). Its
// holding sequence is checked from that state, not from an unheld ring.
TEST(planReader, ReplannedPlanIsCheckedFromTheHoldingState) {
  Plan p = cachedPlan();
  ASSERT_EQ(p.events.size(), 2u);
  const double tGrasp = p.events[0].t;
  size_t first = 0;
  while (first < p.samples.size() && p.samples[first].t <= tGrasp + 1e-9) ++first;
  p.samples.erase(p.samples.begin(), p.samples.begin() + static_cast<std::ptrdiff_t>(first));
  p.events.erase(p.events.begin());
  p.startRing = p.samples.front().ring;
  try {
    validatePlan(p, "replanned");
    ADD_FAILURE() << "a release with nothing held was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not hold the ring"), std::string::npos) << e.what();
  }
  CheckOptions o;
  o.initial.apply(EventType::Grasp, Arm::Right, 7);
  EXPECT_NO_THROW(validatePlan(p, "replanned", o));
  // Held by the left one instead: the samples say right.
  CheckOptions left;
  left.initial.apply(EventType::Grasp, Arm::Left, 7);
  EXPECT_THROW(validatePlan(p, "replanned", left), InputError);
}

TEST(planReader, MinimalFixtureIsValid) {
  const Plan p = readPlan(kFixtures + "/minimal_plan.json");
  EXPECT_EQ(p.joints.size(), 22u);
  EXPECT_EQ(p.samples.size(), 4u);
  EXPECT_EQ(p.problem, "Minimal");
}

TEST(planReader, MalformedPlansNameTheField) {
  const json base = minimalPlanJson();
  auto with = [&](auto edit) {
    json j = base;
    edit(j);
    return j;
  };
  expectFieldError(with([](json& j) { j["samples"][1]["q"].erase(3); }), "samples[1].q", "has 21 values");
  expectFieldError(with([](json& j) { j["samples"][2]["q"][5] = std::numeric_limits<double>::quiet_NaN(); }),
                   "samples[2].q", "finite");
  expectFieldError(with([](json& j) { j["samples"][2]["q"][5] = "x"; }), "samples[2].q", "not a number");
  expectFieldError(with([](json& j) { j["samples"][2]["t"] = 0.5; }), "samples[2].t", "backwards");
  expectFieldError(with([](json& j) { j["samples"][0]["holder"] = "middle"; }), "samples[0].holder",
                   "unknown holder");
  expectFieldError(with([](json& j) { j["samples"][2]["holder"] = "left"; }), "samples[2].holder",
                   "but the events say");
  expectFieldError(with([](json& j) { j["samples"][0]["phase"] = "dance"; }), "samples[0].phase");
  expectFieldError(with([](json& j) { j["samples"][3]["ring"] = {0.65, -0.08, 1.03, 1, 0, 0}; }),
                   "samples[3].ring", "7 numbers");
  expectFieldError(with([](json& j) { j["samples"][3]["ring"][3] = 2.0; }), "samples[3].ring", "not unit");
  expectFieldError(with([](json& j) { j["samples"][1].erase("t"); }), "samples[1].t", "missing");
  expectFieldError(with([](json& j) { j["joints"][3] = "r_elbow_joint"; }), "joints[3]", "unknown joint name");
  expectFieldError(with([](json& j) { j["joints"][16] = j["joints"][15]; }), "joints[16]", "duplicate");
  expectFieldError(with([](json& j) { std::swap(j["events"][0], j["events"][1]); }), "events[0]",
                   "does not hold");
  expectFieldError(with([](json& j) { j["events"][1]["t"] = 0.5; }), "events[1].t", "out of order");
  expectFieldError(with([](json& j) { j["events"][1]["t"] = 7.0; }), "events[1].t", "outside");
  expectFieldError(with([](json& j) { j["events"][0]["arm"] = "middle"; }), "events[0].arm");
  expectFieldError(with([](json& j) { j["events"][0]["grasp"] = 24; }), "events[0].grasp");
  expectFieldError(with([](json& j) { j["events"].erase(1); }), "events", "still held");
  expectFieldError(with([](json& j) { j["grasp_switches"] = 2; }), "grasp_switches", "hand-offs");
  expectFieldError(with([](json& j) { j["start_support"] = "glue"; }), "start_support");
  expectFieldError(with([](json& j) { j["goal_ring"][0] = 0.7; }), "samples[3].ring", "goal_ring");
  expectFieldError(with([](json& j) { j["format"] = "other"; }), "format");
  expectFieldError(with([](json& j) { j["version"] = 2; }), "version");
  expectFieldError(with([](json& j) { j.erase("samples"); }), "samples", "missing");
  expectFieldError(with([](json& j) { j["samples"] = json::array(); }), "samples", "no samples");
  expectFieldError(with([](json& j) { j["samples"][1]["q"][0] = -0.3; }), "samples[1].q", "moves");

  try {
    readPlan(kFixtures + "/truncated_plan.json");
    ADD_FAILURE() << "truncated JSON accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), kFixtures + "/truncated_plan.json");
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
}

TEST(executor, WeldAtCurrentPoseHasZeroResidualAndDoesNotJerk) {
  ModelPtr model = loadModel(kScene);
  mjModel* m = model.get();
  DataPtr data = makeData(m);
  mjData* d = data.get();
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "home"));
  const int ring = mj_name2id(m, mjOBJ_BODY, "ring");
  // An arbitrary ring pose, far from the palm and turned, so every eq_data term matters.
  const int adr = m->jnt_qposadr[m->body_jntadr[ring]];
  Pose odd{Eigen::Vector3d(0.5, -0.3, 1.2), axisAngle(Eigen::Vector3d(1, 2, 3), 0.9)};
  odd.toMujoco(d->qpos + adr, d->qpos + adr + 3);
  mj_forward(m, d);
  for (const char* name : {"grasp_right", "ring_fixture"}) {
    const int eq = mj_name2id(m, mjOBJ_EQUALITY, name);
    for (int e = 0; e < m->neq; ++e)
      if (m->eq_type[e] == mjEQ_WELD) m->eq_active[e] = 0;
    weldAtCurrentPose(m, d, eq);
    mj_forward(m, d);
    int rows = 0;
    for (int i = 0; i < d->nefc; ++i)
      if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == eq) {
        ++rows;
        EXPECT_NEAR(d->efc_pos[i], 0.0, 1e-12) << name << " row " << rows;
      }
    EXPECT_EQ(rows, 6) << name;
  }
  // Hold the ring with the right palm weld for 0.3 s, the arm servoing at rest with gravity
  // compensation: the ring must not jump (it only shares the arm's small sag).
  const int eqF = mj_name2id(m, mjOBJ_EQUALITY, "ring_fixture");
  m->eq_active[eqF] = 0;
  weldAtCurrentPose(m, d, mj_name2id(m, mjOBJ_EQUALITY, "grasp_right"));
  for (int a = 0; a < m->nu; ++a) d->ctrl[a] = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]];
  const Pose before = Pose::fromMujoco(d->xpos + 3 * ring, d->xquat + 4 * ring);
  double maxSpeed = 0;
  for (int s = 0; s < 150; ++s) {
    mj_step1(m, d);
    for (int dof = 0; dof < m->nv; ++dof)
      if (m->dof_jntid[dof] != m->body_jntadr[ring]) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    mj_step2(m, d);
    maxSpeed = std::max(maxSpeed, Eigen::Vector3d(d->qvel + m->jnt_dofadr[m->body_jntadr[ring]]).norm());
  }
  const Pose after = Pose::fromMujoco(d->xpos + 3 * ring, d->xquat + 4 * ring);
  EXPECT_LT((after.p - before.p).norm(), 1e-3);
  EXPECT_LT(angleBetween(after.q, before.q), 5e-3);
  EXPECT_LT(maxSpeed, 0.02);
}

TEST(executor, GraspLiftAndReturnPasses) {
  const Plan& p = cachedPlan();
  const ExecutionResult r = execute(p, kScene);
  printResult(r);
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(r.reasons.empty());
  EXPECT_EQ(r.grasps, 1);
  EXPECT_EQ(r.releases, 1);
  EXPECT_LT(r.finalPositionError, 0.005);
  EXPECT_LT(r.finalAngleError, 0.05);
  EXPECT_LT(r.maxPenetration, 0.001);
  EXPECT_LT(r.ringDeviation, 0.005);
  ASSERT_EQ(r.tracking.size(), 4u);
  EXPECT_LT(r.tracking[0].maxError, 0.02);  // right arm
  EXPECT_LT(r.tracking[1].maxError, 0.02);  // left arm (still)
  // The plan, the wait for the grip (the plan clock stood), the settle.
  EXPECT_EQ(r.graspMode, "friction");
  ASSERT_EQ(r.holds.size(), 1u);
  EXPECT_GT(r.gripWait, 0.1);
  EXPECT_LT(r.gripWait, 0.2);
  EXPECT_NEAR(r.simTime, p.duration() + r.gripWait + ExecOptions{}.settleTime, 0.01);
  EXPECT_LT(r.holds[0].maxSlip, 0.001);
  EXPECT_LT(r.finalSpeed, 0.001);
  // The ring really moved with the hand: the plan's ring path reaches 2.2 cm from the start.
  double far = 0;
  for (const auto& s : p.samples) far = std::max(far, (s.ring.p - p.startRing.p).norm());
  EXPECT_GT(far, 0.02);
  const json j = r.toJson();
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_TRUE(j["tracking"].contains("right_arm"));
}

TEST(executor, FramesArriveAtTheRequestedRateWithOverlayInfo) {
  // The first 1.5 s of the plan (the approach) at 10 fps: frames at t = 0, 0.1, ... 2.5 (+1 s settle).
  Plan p = cachedPlan();
  while (p.samples.back().t > 1.5) p.samples.pop_back();
  p.events.clear();
  p.goalRing = p.samples.back().ring;
  struct Collect : FrameSink {
    std::vector<FrameInfo> got;
    int finished = 0;
    void frame(const FrameInfo& f) override { got.push_back(f); }
    void finish() override { ++finished; }
  } sink;
  ExecOptions o;
  o.frameRate = 10;
  int disturbed = 0;
  o.disturbance = [&](const mjModel*, mjData*, double) { ++disturbed; };
  const ExecutionResult r = execute(p, kScene, o, &sink);
  const int expected = static_cast<int>(std::floor((p.duration() + o.settleTime) * 10 + 1e-9)) + 1;
  ASSERT_EQ(static_cast<int>(sink.got.size()), expected);
  EXPECT_EQ(r.frames, expected);
  EXPECT_EQ(sink.finished, 1);
  EXPECT_EQ(disturbed, r.steps);
  for (size_t i = 0; i < sink.got.size(); ++i) {
    EXPECT_NEAR(sink.got[i].time, 0.1 * static_cast<double>(i), 1e-6);
    EXPECT_EQ(sink.got[i].frameIndex, static_cast<int>(i));
    EXPECT_EQ(sink.got[i].frameCount, expected);
    EXPECT_EQ(sink.got[i].problem, "SyntheticGraspLift");
    EXPECT_EQ(sink.got[i].phase, "approach");
  }
  EXPECT_TRUE(r.passed);
}

TEST(executor, TeleportedRingSampleFailsTheVerdict) {
  Plan p = cachedPlan();
  // A sample in the middle of the held motion, its ring moved 5 cm up.
  size_t k = 0;
  for (size_t i = 0; i < p.samples.size(); ++i)
    if (p.samples[i].holder == Holder::Right && p.samples[i].t > p.events[0].t + 0.5) {
      k = i;
      break;
    }
  ASSERT_GT(k, 0u);
  p.samples[k].ring.p.z() += 0.05;
  const ExecutionResult r = execute(p, kScene);
  printResult(r);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.ringDeviationSample, static_cast<int>(k));
  EXPECT_NEAR(r.ringDeviation, 0.05, 0.005);
  ASSERT_FALSE(r.reasons.empty());
  EXPECT_NE(r.reasons[0].find("off the plan's ring path"), std::string::npos) << r.reasons[0];
  // The same jump in a file breaks the contract's step limit, and the reader says where.
  try {
    parsePlan(planToJson(p), "plan.json");
    ADD_FAILURE() << "teleported plan accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "samples[" + std::to_string(k) + "].ring") << e.what();
  }
}

// Fingers opened mid-hold (the gripper commanded open 1 s into the hold, the plan going on):
// nothing else holds the ring, so it falls out of the hand and the verdict fails.
TEST(executor, FingersOpenedMidHoldDropTheRing) {
  const Plan& p = cachedPlan();
  ASSERT_FALSE(p.events.empty());
  ModelPtr probe = loadModel(kScene);
  const int gripper = mj_name2id(probe.get(), mjOBJ_ACTUATOR, "r_gripper");
  ASSERT_GE(gripper, 0);
  const double openAt = p.events[0].t + 1.0;
  ExecOptions o;
  ASSERT_EQ(o.grasp, GraspMode::Friction);
  o.disturbance = [&](const mjModel*, mjData* d, double t) {
    if (t >= openAt) d->ctrl[gripper] = 0.45;  // wide open
  };
  const ExecutionResult r = execute(p, kScene, o);
  printResult(r);
  EXPECT_FALSE(r.passed);
  // The plan lifts the ring by only 1 cm: it falls from the hand onto the card's rim and below.
  EXPECT_GT(r.ringDeviation, 0.02);
  EXPECT_GT(r.finalPositionError, 0.02);
  ASSERT_EQ(r.holds.size(), 1u);
  EXPECT_GT(r.holds[0].maxSlip, 0.02) << "the ring left the hand";
}

// A weld is made only where both pads touch the tube. The plan as it is passes in weld mode; the
// same plan with the ring (and the plan's ring) 3 cm further along the approach, past the
// fingertips, asks for a weld with the pads 3 cm off the tube: no weld, "grasp without contact".
TEST(executor, WeldNeedsBothPadsOnTheTube) {
  ExecOptions o;
  o.grasp = GraspMode::Weld;
  const ExecutionResult good = execute(cachedPlan(), kScene, o);
  printResult(good);
  EXPECT_TRUE(good.passed);
  EXPECT_EQ(good.graspMode, "weld");
  ASSERT_EQ(good.holds.size(), 1u);
  EXPECT_TRUE(good.holds[0].gripStood);
  EXPECT_EQ(good.gripWait, 0.0);

  Plan p = cachedPlan();
  // The grasp's approach: from the grasp point 45 deg above the ring's near side to its centre.
  const double phi = 0.785;
  const Eigen::Vector3d off = 0.03 * Eigen::Vector3d(std::cos(phi), 0, -std::sin(phi));
  for (Sample& s : p.samples) s.ring.p += off;
  p.startRing.p += off;
  p.goalRing.p += off;
  const ExecutionResult bad = execute(p, kScene, o);
  printResult(bad);
  EXPECT_FALSE(bad.passed);
  ASSERT_FALSE(bad.reasons.empty());
  EXPECT_NE(bad.reasons[0].find("grasp without contact"), std::string::npos) << bad.reasons[0];
  ASSERT_EQ(bad.holds.size(), 1u);
  EXPECT_FALSE(bad.holds[0].gripStood);
  const json j = bad.toJson();
  EXPECT_EQ(j["grasp_mode"], "weld");
  EXPECT_EQ(j["grasp_failures"].size(), 1u);
}

// A resting goal's last release is a drop: physics puts the ring down and it leaves the plan's
// ring, which stays at the drop pose. That must not ask for a replan (it would grasp the ring
// again). The synthetic plan returns the ring to its start, ~19 mm above the rim, and lets go
// there with a resting goal: the ring falls onto the rim while the fingers open and retreat.
TEST(executor, NoReplanAfterARestingGoalsDrop) {
  Plan p = cachedPlan();
  p.goalSupport = Support::Resting;
  ExecOptions o;
  int calls = 0;
  o.replanner = [&](const ExecState&, std::string& why) -> std::optional<Plan> {
    ++calls;
    why = "the test's replanner has no plan";
    return std::nullopt;
  };
  const ExecutionResult r = execute(p, kScene, o);
  printResult(r);
  EXPECT_GT(r.finalPositionError, 0.01) << "the released ring no longer falls off the plan's goal; the test proves nothing";
  EXPECT_EQ(calls, 0);
  EXPECT_TRUE(r.replans.empty());
}

TEST(executeCommand, PassingAndFailingRuns) {
  const fs::path good = tempDir("good");
  writeRunDir(good, cachedPlan());
  std::string out;
  EXPECT_EQ(runTangle("execute '" + good.string() + "'", &out), 0) << out;
  std::ifstream f(good / "execution.json");
  const json j = json::parse(f);
  EXPECT_TRUE(j["passed"].get<bool>()) << j.dump(1);
  EXPECT_EQ(j["format"], "tangle-execution");

  // A plan that claims the ring rests at its start pose; it hangs in the air there, so it falls
  // onto the card's rim: the final pose is far from the goal, exit 1.
  Plan p = cachedPlan();
  while (p.samples.back().t > 1.0) p.samples.pop_back();
  p.events.clear();
  p.startSupport = p.goalSupport = Support::Resting;
  const fs::path bad = tempDir("bad");
  writeRunDir(bad, p);
  EXPECT_EQ(runTangle("execute '" + bad.string() + "'", &out), 1) << out;
  std::ifstream g(bad / "execution.json");
  const json k = json::parse(g);
  EXPECT_FALSE(k["passed"].get<bool>());
  EXPECT_GT(k["final_ring"]["position_error_m"].get<double>(), 0.01);

  // Bad input: exit 2 with one line naming the file and the field.
  const fs::path broken = tempDir("broken");
  writeRunDir(broken, cachedPlan());
  json pj = planToJson(cachedPlan());
  pj["samples"][5]["q"].erase(0);
  std::ofstream((broken / "plan.json").string()) << pj.dump();
  EXPECT_EQ(runTangle("execute '" + broken.string() + "'", &out), 2) << out;
  EXPECT_NE(out.find("samples[5].q"), std::string::npos) << out;
}

// The final-pose report splits the ring's orientation error about its own axis: a turn about
// that axis is all twist, a turn about an axis across it all tilt, and a mix splits as composed.
TEST(finalPose, TiltAndTwistSplitAboutTheRingsAxis) {
  const Eigen::Quaterniond goal(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const auto spun = tangle::sim::tiltAndTwist(goal, goal * Eigen::Quaterniond(Eigen::AngleAxisd(0.06, z)), z);
  EXPECT_NEAR(spun.twist, 0.06, 1e-9);
  EXPECT_NEAR(spun.tilt, 0.0, 1e-7);
  const auto tipped = tangle::sim::tiltAndTwist(goal, goal * Eigen::Quaterniond(Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX())), z);
  EXPECT_NEAR(tipped.tilt, 0.04, 1e-9);
  EXPECT_NEAR(tipped.twist, 0.0, 1e-9);
  const Eigen::Quaterniond both = goal * Eigen::Quaterniond(Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitY())) *
                                  Eigen::Quaterniond(Eigen::AngleAxisd(0.1, z));
  const auto mixed = tangle::sim::tiltAndTwist(goal, both, z);
  EXPECT_NEAR(mixed.tilt, 0.04, 1e-9);
  EXPECT_NEAR(mixed.twist, 0.1, 1e-9);
  EXPECT_LE(mixed.tilt, tangle::sim::angleBetween(goal, both) + 1e-12);
}

// A resting goal bounds the tilt as any goal bounds the orientation, and the twist about the
// ring's own axis, which physics leaves free, by maxRestTwist; a fixture goal bounds the whole turn.
TEST(finalPose, ARestingGoalBoundsTiltAndTwistApart) {
  const ModelPtr m = loadModel(std::string(TANGLE_SOURCE_DIR) + "/models/puzzle/ring_card.xml");
  const DataPtr d = makeData(m.get());
  const Measured none;
  const VerdictLimits limits;
  auto reasons = [&](double tilt, double twist, bool resting) {
    FinalRingError f;
    f.split = {tilt, twist};
    f.angle = std::hypot(tilt, twist);  // an upper bound is enough here
    f.resting = resting;
    std::string all;
    for (const std::string& r : verdict(none, f, limits, m.get(), d.get())) all += r + "\n";
    return all;
  };
  EXPECT_EQ(reasons(0.01, 0.15, true), "");
  EXPECT_NE(reasons(0.01, 0.25, true).find("about its own axis"), std::string::npos);
  EXPECT_NE(reasons(0.06, 0.0, true).find("tilted 0.0600 rad"), std::string::npos);
  EXPECT_NE(reasons(0.01, 0.15, false).find("final ring orientation"), std::string::npos);
  EXPECT_EQ(reasons(0.01, 0.04, false), "");
}
