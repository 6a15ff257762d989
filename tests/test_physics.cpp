// Issue 5's gate: every problem's plan, on two seeds, carried out in MuJoCo physics (gravity on,
// position servos, friction grasps) ends at the goal with no deep penetration (exec/ verdict),
// and the numbers in execution.json agree with the verdict.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

class PhysicsProblem : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(PhysicsProblem, TwoSeedsExecuteToTheGoal) {
  const std::string p = GetParam();
  for (int seed : {1, 2}) {
    const fs::path out = fs::temp_directory_path() / ("tangle_physics_" + p + std::to_string(seed) + "_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const std::string cmd = std::string(TANGLE_BINARY) + " solve " + TANGLE_SOURCE_DIR + "/scenarios/" + p +
                            ".yaml --seed " + std::to_string(seed) + " --execute --out " + out.string() + " > " +
                            out.string() + ".log 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream log(out.string() + ".log");
    const std::string text((std::istreambuf_iterator<char>(log)), {});
    ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << p << " seed " << seed << ":\n" << text;
    const auto ex = nlohmann::json::parse(std::ifstream(out / "execution.json"));
    EXPECT_TRUE(ex["passed"].get<bool>()) << ex.dump(1);
    EXPECT_LT(ex["final_ring"]["position_error_m"].get<double>(), 0.005);
    EXPECT_LT(ex["final_ring"]["angle_error_rad"].get<double>(), 0.05);
    EXPECT_LT(ex["penetration"]["max_depth_m"].get<double>(), 0.001);
    // Friction grasps (the default): the ring held by contact, issue 13's slip and rest targets.
    EXPECT_EQ(ex["grasp_mode"], "friction");
    EXPECT_LT(ex["max_slip_m"].get<double>(), 0.002);
    EXPECT_LT(ex["max_slip_rad"].get<double>(), 0.02);
    EXPECT_LT(ex["final_ring"]["speed_m_s"].get<double>(), 0.001);
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}

INSTANTIATE_TEST_SUITE_P(AllProblems, PhysicsProblem,
                         ::testing::Values("takeout", "flipreinsert", "changehole", "centerhook"));
