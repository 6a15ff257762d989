// The two-level success-rate gate on random instances (ctest -L regression): `tangle instances
// all` writes a fixed seeded set of scenario files per family (every hook site, both signs,
// random spin/tilt/offset, free goals the arms reach), each is solved by the real `tangle solve
// FILE --seed 1`, and every plan is replayed by the test-side validator (tests/plan_validator.hpp,
// no planner code). The rate over all families must reach kMinRate; failures are listed by the
// phase report.json names. TANGLE_INSTANCES_COUNT / TANGLE_INSTANCES_SEED enlarge the set for a
// measurement (docs/ring-planner.md); the defaults keep the test near a minute on 2 cores.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/plan_validator.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;

namespace {

using testutil::slurp;
using testutil::topologyOf;

constexpr int kDefaultCount = 5;  // instances per family
constexpr double kMinRate = 0.9;  // of all instances: >= 18 of 20 by default (measured: docs/ring-planner.md)
const char* const kFamilies[] = {"takeout", "changehole", "flipreinsert", "centerhook"};

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path freshDir(const std::string& what) {
  const fs::path root = fs::temp_directory_path() / ("tangle_instances_" + what + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

std::string instancesCommand(const fs::path& out, int count, int seed) {
  fs::create_directories(out);
  return std::string(TANGLE_BINARY) + " instances all --count " + std::to_string(count) + " --seed " +
         std::to_string(seed) + " --out " + out.string() + " > " + out.string() + "/instances.log 2>&1";
}

}  // namespace

TEST(RandomInstances, TwoLevelSolvesPassTheValidator) {
  const int count = envInt("TANGLE_INSTANCES_COUNT", kDefaultCount);
  const int seed = envInt("TANGLE_INSTANCES_SEED", 1);
  const fs::path root = freshDir("solve");
  ASSERT_EQ(run(instancesCommand(root / "set", count, seed)), 0) << slurp(root / "set" / "instances.log");
  int total = 0, valid = 0;
  std::map<std::string, int> byPhase;
  for (const char* family : kFamilies) {
    int ok = 0;
    double worst = 0, sum = 0, drift = 0;
    for (int k = 1; k <= count; ++k) {
      const std::string name = std::string(family) + "-" + std::to_string(k);
      const fs::path file = root / "set" / family / (name + ".yaml");
      const fs::path out = root / name;
      ++total;
      const auto t0 = std::chrono::steady_clock::now();
      const int code = run(std::string(TANGLE_BINARY) + " solve " + file.string() + " --seed 1 --out " + out.string() +
                           " > " + out.string() + ".log 2>&1");
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      worst = std::max(worst, wall);
      sum += wall;
      if (code != 0) {
        std::string phase = "exit " + std::to_string(code);
        if (fs::exists(out / "report.json")) {
          const auto rep = nlohmann::json::parse(std::ifstream(out / "report.json"));
          phase = rep.value("failed_phase", phase);
          std::printf("  %s: %s: %s (%.1f s)\n", name.c_str(), phase.c_str(), rep.value("failure", "").c_str(), wall);
        } else {
          std::printf("  %s: %s\n%s", name.c_str(), phase.c_str(), slurp(out.string() + ".log").c_str());
        }
        EXPECT_NE(code, 2) << name << ": a generated instance must be valid input\n" << slurp(out.string() + ".log");
        ++byPhase[phase];
        continue;
      }
      const auto r = plancheck::validate(out.string(), [&](int a0, int b0, int a1, int b1) {
        return topologyOf(family, a0, b0, a1, b1);
      });
      if (!r.ok) {
        std::printf("  %s: validator: %s", name.c_str(), r.summary().c_str());
        ++byPhase["validator"];
        continue;
      }
      ++ok;
      drift = std::max(drift, r.worstGripDrift);
      fs::remove_all(out);
    }
    valid += ok;
    // Grip drift: ring travel in a holding tool since the hold began (validator's measure, pos +
    // R * angle); the target is the IK tolerance, 0.5 mm / 0.005 rad.
    std::printf("%s: %d/%d valid plans; mean wall %.2f s, slowest %.2f s; worst grip drift %.2f mm\n", family, ok,
                count, sum / count, worst, drift * 1e3);
    std::fflush(stdout);
  }
  for (const auto& [phase, n] : byPhase) std::printf("failed in %s: %d\n", phase.c_str(), n);
  std::printf("all families: %d/%d (%.1f %%) valid\n", valid, total, 100.0 * valid / total);
  EXPECT_GE(valid, kMinRate * total) << "two-level success rate on random instances below " << 100 * kMinRate << " %";
  if (valid == total) fs::remove_all(root);  // kept for a look when something failed
}

// Same seed, same files; and an instance given too little time for a solution ends with exit 1
// within the limit + 10 %, naming the phase. "Too little" is measured on this machine: the
// instance's own set-up plus a sixth of the planning an unlimited solve of it needed.
TEST(RandomInstances, SameSeedSameFilesAndNoSolutionInTimeStopsInTime) {
  const fs::path a = freshDir("a"), b = freshDir("b");
  ASSERT_EQ(run(instancesCommand(a, 2, 3)), 0) << slurp(a / "instances.log");
  ASSERT_EQ(run(instancesCommand(b, 2, 3)), 0) << slurp(b / "instances.log");
  for (const char* family : kFamilies)
    for (int k = 1; k <= 2; ++k) {
      const fs::path f = fs::path(family) / (std::string(family) + "-" + std::to_string(k) + ".yaml");
      ASSERT_TRUE(fs::exists(a / f)) << f;
      EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
    }
  EXPECT_NE(slurp(a / "takeout" / "takeout-1.yaml"), slurp(a / "takeout" / "takeout-2.yaml"));

  const std::string instance = (a / "centerhook" / "centerhook-1.yaml").string();
  const auto solveWithin = [&](const std::string& name, const std::string& extra) {
    return run(std::string(TANGLE_BINARY) + " solve " + instance + " --seed 1 " + extra + " --out " +
               (a / name).string() + " > " + (a / name).string() + ".log 2>&1");
  };
  const int fullCode = solveWithin("full", "");
  ASSERT_TRUE(fs::exists(a / "full" / "report.json")) << slurp(a / "full.log");
  const auto whole = nlohmann::json::parse(std::ifstream(a / "full" / "report.json"));
  const double setup0 = whole["time"]["setup"].get<double>(), total0 = whole["time"]["total"].get<double>();
  const double limit = setup0 + (total0 - setup0) / 6;

  const auto t0 = std::chrono::steady_clock::now();
  const int code = solveWithin("short", "--time-limit " + std::to_string(limit));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(code, 1) << "an unlimited solve took " << total0 << " s (exit " << fullCode << "), limit " << limit
                     << " s\n" << slurp(a / "short.log");
  ASSERT_TRUE(fs::exists(a / "short" / "report.json")) << slurp(a / "short.log");
  const auto rep = nlohmann::json::parse(std::ifstream(a / "short" / "report.json"));
  EXPECT_FALSE(rep["success"].get<bool>());
  EXPECT_FALSE(rep["failed_phase"].get<std::string>().empty()) << rep.dump();
  // T + 10 %, plus a margin for a loaded machine; the process adds start-up and writing. The
  // models' compilation (time.setup, ~0.3 s quiet, over 1 s on a machine loaded 9x) cannot be
  // interrupted, so it is allowed on top; the 1 s margin covers the first candidate grasps' IK
  // (~0.1 s quiet, 0.8 s at load average 18, measured 08:30 UTC).
  const double setup = rep["time"]["setup"].get<double>();
  EXPECT_LT(rep["time"]["total"].get<double>(), std::max(limit, setup) * 1.1 + 1.0) << rep.dump();
  EXPECT_LT(wall, std::max(limit, setup) * 1.1 + 3.0);
  std::printf("CenterHook instance, %.2f s of a %.2f s solve: exit %d, failed_phase %s, %.2f s planning, %.2f s wall\n",
              limit, total0, code, rep["failed_phase"].get<std::string>().c_str(), rep["time"]["total"].get<double>(),
              wall);
  fs::remove_all(a);
  fs::remove_all(b);
}
