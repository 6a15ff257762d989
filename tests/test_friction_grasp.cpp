// The contact model of docs/physics.md on the committed scene: a gripper commanded shut on the
// tube holds the ring by friction alone (no weld) under gravity, and when it opens the ring falls.
// With the model before (kp 20, mixed pad parameters, impratio 10) the first part fails: the
// ring turned out of the hand.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "planner/robot/robot.hpp"
#include "planner/grasp/grasp_set.hpp"
#include "planner/robot/ik.hpp"
#include "planner/scenario.hpp"
#include "sim/collision.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

using namespace tangle;
namespace fs = std::filesystem;

namespace {

class FrictionGrasp : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::installMujocoHandlers();
    model_ = sim::loadModel(sim::sourcePath("models/scene.xml"));
    m_ = model_.get();
    data_ = sim::makeData(m_);
    d_ = data_.get();
    robot_ = std::make_unique<planner::Robot>(m_, "scene");
    puzzle_ = sim::Puzzle::find(m_, "scene");
  }

  // One step the executor's way: arm dofs gravity-compensated.
  void step() {
    mj_step1(m_, d_);
    for (plan::Arm s : {plan::Arm::Right, plan::Arm::Left})
      for (int dof : robot_->arm(s).dofAdr) d_->qfrc_applied[dof] = d_->qfrc_bias[dof];
    mj_step2(m_, d_);
  }
  void run(double seconds) {
    const double end = d_->time + seconds;
    while (d_->time < end) step();
  }
  sim::Pose ringInTool(const planner::ArmInfo& arm) {
    mj_forward(m_, d_);
    return planner::toolPose(d_, arm).inverse() *
           sim::Pose::fromMujoco(d_->xpos + 3 * puzzle_.ringBody, d_->xquat + 4 * puzzle_.ringBody);
  }

  sim::ModelPtr model_;
  mjModel* m_ = nullptr;
  sim::DataPtr data_;
  mjData* d_ = nullptr;
  std::unique_ptr<planner::Robot> robot_;
  sim::Puzzle puzzle_;
};

TEST_F(FrictionGrasp, ShutGripperHoldsTheRingAndOpeningDropsIt) {
  using Side = plan::Arm;
  const planner::ArmInfo& arm = robot_->arm(Side::Right);
  const auto grasps = planner::makeGraspSet(puzzle_.ring);
  const planner::Grasp& g = grasps.at(2);  // p0-aligned-regular: the ring hangs off the pads sideways
  // The ring flat in free space in front of the robot, on the right.
  const sim::Pose ring = puzzle_.cardPose(m_) * planner::parsePoseSpec("-0.2,0.05,-0.25:x-90", "test", "ring");
  mj_resetDataKeyframe(m_, d_, mj_name2id(m_, mjOBJ_KEY, "home"));
  puzzle_.setRingPose(std::span<double>(d_->qpos, static_cast<size_t>(m_->nq)), ring);
  for (Side s : {Side::Right, Side::Left})
    for (int adr : robot_->arm(s).fingerQposAdr) d_->qpos[adr] = planner::Robot::kFingerOpen;
  sim::CollisionChecker checker(m_);
  std::mt19937_64 rng(1);
  bool reached = false;
  for (int attempt = 0; attempt < 20 && !reached; ++attempt) {
    for (size_t i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(arm.continuous[i] ? -M_PI : arm.lower[i], arm.continuous[i] ? M_PI : arm.upper[i]);
      d_->qpos[arm.qposAdr[i]] = attempt == 0 ? robot_->keyArm("side", Side::Right)[i] : u(rng);
    }
    reached = planner::solveIk(d_, arm, ring * g.ringToTool, planner::IkOptions{.maxIterations = 200}).converged &&
              checker.check(std::span<const double>(d_->qpos, static_cast<size_t>(m_->nq))).valid;
  }
  ASSERT_TRUE(reached) << "no collision-free IK solution for " << g.name;

  // The ring on its fixture weld while the fingers close; every servo holds its joint.
  mj_forward(m_, d_);
  const int fixture = mj_name2id(m_, mjOBJ_EQUALITY, "ring_fixture");
  ASSERT_GE(fixture, 0);
  for (int eq = 0; eq < m_->neq; ++eq)
    if (m_->eq_type[eq] == mjEQ_WELD) m_->eq_active[eq] = 0;
  mjtNum* e = m_->eq_data + mjNEQDATA * fixture;  // body1 = ring, body2 = world: anchor at the ring
  mju_zero(e, 6);
  for (int i = 0; i < 3; ++i) e[i] = d_->xpos[3 * puzzle_.ringBody + i];
  mjtNum inv[4];
  mju_negQuat(inv, d_->xquat + 4 * puzzle_.ringBody);
  for (int i = 0; i < 4; ++i) e[6 + i] = inv[i];
  m_->eq_active[fixture] = 1;
  for (int a = 0; a < m_->nu; ++a) d_->ctrl[a] = d_->qpos[m_->jnt_qposadr[m_->actuator_trnid[2 * a]]];
  const int gripper = mj_name2id(m_, mjOBJ_ACTUATOR, "r_gripper");
  d_->ctrl[gripper] = 0;  // shut: the actuator's force limit sets the squeeze
  run(0.5);

  // Fixture off: only the pads hold it.
  m_->eq_active[fixture] = 0;
  const sim::Pose ref = ringInTool(arm);
  const double z0 = d_->xpos[3 * puzzle_.ringBody + 2];
  run(2.0);
  const sim::Pose held = ringInTool(arm);
  EXPECT_LT((held.p - ref.p).norm(), 0.001) << "the ring slid in the hand";
  EXPECT_LT(sim::angleBetween(held.q, ref.q), 0.01) << "the ring turned in the hand";
  // Both pads on the tube, not deep in it.
  int padTouches[2] = {0, 0};
  double deepest = 0;
  const int pads[2] = {mj_name2id(m_, mjOBJ_GEOM, "r_gripper_l_finger_tip_pad"),
                       mj_name2id(m_, mjOBJ_GEOM, "r_gripper_r_finger_tip_pad")};
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    for (int k = 0; k < 2; ++k)
      if ((con.geom1 == pads[k] || con.geom2 == pads[k]) &&
          (m_->geom_bodyid[con.geom1] == puzzle_.ringBody || m_->geom_bodyid[con.geom2] == puzzle_.ringBody)) {
        ++padTouches[k];
        deepest = std::max(deepest, -con.dist);
      }
  }
  EXPECT_GT(padTouches[0], 0);
  EXPECT_GT(padTouches[1], 0);
  EXPECT_LT(deepest, 0.0005);

  // Open: the ring falls out of the hand.
  d_->ctrl[gripper] = planner::Robot::kFingerOpen;
  run(0.5);
  mj_forward(m_, d_);
  EXPECT_GT(z0 - d_->xpos[3 * puzzle_.ringBody + 2], 0.2) << "the ring did not fall when the fingers opened";
}

// FlipReinsert (seed 1: four holds, three hand-offs) solved and executed with friction grasps, no
// weld: every hold stands, the ring stays in each hand within 2 mm / 0.02 rad through every
// hand-off, and the run passes the verdict. With the weaker grip of before (kp 20, impratio 10)
// the ring turns out of the hand (docs/physics.md).
TEST(FrictionExecution, HoldsThroughHandOffs) {
  const fs::path out = fs::temp_directory_path() / ("tangle_friction_handoff_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string("'") + TANGLE_BINARY + "' solve '" + TANGLE_SOURCE_DIR +
                          "/scenarios/flipreinsert.yaml' --seed 1 --execute --grasp friction --out '" + out.string() +
                          "' > '" + out.string() + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(out.string() + ".log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << text;
  const auto ex = nlohmann::json::parse(std::ifstream(out / "execution.json"));
  EXPECT_TRUE(ex["passed"].get<bool>()) << ex["reasons"].dump();
  EXPECT_EQ(ex["grasp_mode"], "friction");
  const auto& holds = ex["holds"];
  ASSERT_GE(holds.size(), 2u);
  int handOffs = 0;
  for (size_t i = 0; i < holds.size(); ++i) {
    const auto& h = holds[i];
    EXPECT_TRUE(h["grip_stood"].get<bool>()) << h.dump();
    EXPECT_LT(h["max_slip_m"].get<double>(), 0.002) << h.dump();
    EXPECT_LT(h["max_slip_rad"].get<double>(), 0.02) << h.dump();
    EXPECT_GT(h["grip_wait_s"].get<double>(), 0.0) << h.dump();
    // A hand-off: the next hold begins before this one ends, with the other arm.
    if (i + 1 < holds.size() && holds[i + 1]["t_grasp"].get<double>() < h["t_release"].get<double>() &&
        holds[i + 1]["arm"] != h["arm"])
      ++handOffs;
  }
  EXPECT_GE(handOffs, 1);
  EXPECT_LT(ex["penetration"]["grip_m"].get<double>(), 0.0005);
  EXPECT_LT(ex["final_ring"]["speed_m_s"].get<double>(), 0.001);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

}  // namespace
