// The CI-sized regression gate (ctest -L regression): per problem, K = 5 fixed seeds through the
// real `tangle solve`, every plan replayed by the test-side validator (tests/plan_validator.hpp,
// no planner code). Fails as soon as the success rate drops below 100 %. tests/test_solve.cpp
// holds the longer 10-seed version.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/plan_validator.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;

namespace {

using testutil::slurp;
using testutil::topologyOf;

constexpr int kSeeds = 5;

class Regression : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Regression, EverySeedGivesAValidPlan) {
  const std::string p = GetParam();
  const fs::path root = fs::temp_directory_path() / ("tangle_regression_" + p + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  int solved = 0;
  double planSeconds = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const fs::path out = root / ("seed" + std::to_string(seed));
    const std::string cmd = std::string(TANGLE_BINARY) + " solve " + TANGLE_SOURCE_DIR + "/scenarios/" + p +
                            ".yaml --seed " + std::to_string(seed) + " --out " + out.string() + " > " +
                            out.string() + ".log 2>&1";
    const int rc = std::system(cmd.c_str());
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    if (code != 0) {
      ADD_FAILURE() << p << " seed " << seed << ": tangle solve exited " << code << ":\n" << slurp(out.string() + ".log");
      continue;
    }
    const nlohmann::json rep = nlohmann::json::parse(std::ifstream(out / "report.json"));
    planSeconds += rep["time"]["total"].get<double>();
    const auto r = plancheck::validate(out.string(), [&](int a0, int b0, int a1, int b1) { return topologyOf(p, a0, b0, a1, b1); });
    EXPECT_TRUE(r.ok) << p << " seed " << seed << ": " << r.samples << " samples, worst penetration "
                      << r.worstPenetration * 1e3 << " mm\n" << r.summary();
    solved += r.ok;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %d/%d seeds valid; %.1f s of planning, %.1f s wall (solve + validation)\n", p.c_str(), solved,
              kSeeds, planSeconds, wall);
  EXPECT_EQ(solved, kSeeds) << p << ": success rate " << 100.0 * solved / kSeeds << " % < 100 %";
  if (solved == kSeeds) fs::remove_all(root);  // kept for a look when something failed
}

INSTANTIATE_TEST_SUITE_P(AllProblems, Regression, ::testing::Values("takeout", "flipreinsert", "changehole", "centerhook"));
