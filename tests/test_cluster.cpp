// bench/slurm and `tangle-bench --slurm` on a real Slurm (ctest -L cluster). ctest starts a single-node cluster with
// scripts/slurm-local.sh before these tests and stops it after them, even when they fail
// (fixture slurm_cluster, tests/CMakeLists.txt; TANGLE_SLURM_DIR names its folder). Run by hand,
// the test binary starts and stops a cluster of its own. Without root or without slurm-wlm the
// tests say so and are skipped.
//
// The arrays run in the cluster's `oversubscribed` partition, where up to 4 tasks share a core:
// there the %M cap, not the CPU count, is what limits how many tasks run at once.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bench/slurm.hpp"
#include "tests/bench_compare.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
namespace sl = tangle::slurm;
using testutil::slurp;

namespace {

const std::string kScript = std::string(TANGLE_SOURCE_DIR) + "/scripts/slurm-local.sh";

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool onPath(const std::string& exe) {
  return sh("command -v " + exe + " >/dev/null 2>&1 || [ -x /usr/sbin/" + exe + " ]") == 0;
}

// Why the cluster cannot run here ("" if it can).
std::string cannotRun() {
  if (::geteuid() != 0) return "needs root: scripts/slurm-local.sh runs munged, slurmctld and slurmd as root";
  for (const char* exe : {"sbatch", "squeue", "scancel", "sinfo", "slurmctld", "slurmd", "munged"})
    if (!onPath(exe))
      return std::string("slurm-wlm / munge not installed (no ") + exe + "): run scripts/install-deps.sh";
  return "";
}

// Largest number of tasks whose [start, end] intervals overlap.
int maxConcurrent(const std::vector<sl::StatusRecord>& recs) {
  std::vector<std::pair<double, int>> events;
  for (const auto& r : recs) {
    events.emplace_back(r.start, +1);
    events.emplace_back(r.end, -1);
  }
  std::sort(events.begin(), events.end());  // an end sorts before a start at the same instant
  int now = 0, most = 0;
  for (const auto& [t, d] : events) most = std::max(most, now += d);
  return most;
}

class Cluster : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    skip_ = cannotRun();
    if (!skip_.empty()) return;
    if (const char* d = std::getenv("TANGLE_SLURM_DIR"); d && *d) {
      dir_ = d;  // ctest's fixture started it
    } else {
      dir_ = fs::temp_directory_path() / ("tangle-slurm-" + std::to_string(::getpid()));
      own_ = true;
      if (sh("bash " + kScript + " start " + dir_.string() + " >/dev/null") != 0) {
        failed_ = "scripts/slurm-local.sh start " + dir_.string() + " failed (its output is above)";
        return;
      }
    }
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  }
  static void TearDownTestSuite() {
    if (!own_) return;
    if (sh("bash " + kScript + " stop " + dir_.string()) == 0) fs::remove_all(dir_);
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_TRUE(failed_.empty()) << failed_;
    ASSERT_TRUE(fs::exists(dir_ / "slurm.conf")) << "no cluster in " << dir_ << " (did the fixture start it?)";
    const auto name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    work_ = dir_ / "tests" / (std::string(name) + "-" + std::to_string(::getpid()));
    fs::remove_all(work_);
    fs::create_directories(work_);
  }

  sl::WaitOptions quickWait() const {
    sl::WaitOptions o;
    o.pollMin = 0.2;
    o.pollMax = 1;
    o.timeout = 180;
    o.settle = 3;
    return o;
  }

  static inline std::string skip_, failed_;
  static inline fs::path dir_;
  static inline bool own_ = false;
  fs::path work_;
};

}  // namespace

// Four tasks, at most two at once; task 3 fails on purpose until a flag file exists, and is then
// resubmitted alone.
TEST_F(Cluster, FourTasksCapTwoThenResubmitTheFailedOne) {
  const fs::path out = work_ / "out";
  fs::create_directories(out);
  sl::ArrayJob job;
  job.dir = work_ / "job";
  job.tasks = 4;
  job.maxRunning = 2;
  job.partition = "oversubscribed";
  job.time = "5";
  job.name = "tangle-cluster-test";
  job.command = {"/bin/bash", "-c",
                 R"(echo "task $1 running" >&2; sleep 2
                    if [ "$1" = 3 ] && [ ! -e "$2/fixed" ]; then echo "task 3 fails on purpose" >&2; exit 7; fi
                    echo "$1 of $3" > "$2/task-$1")",
                 "task", "{task}", out.string(), "{tasks}"};

  const std::string id = sl::submit(job);
  const sl::ArrayReport rep = sl::wait(job, id, {}, quickWait());
  EXPECT_EQ(rep.jobId, id);
  EXPECT_FALSE(rep.timedOut);
  EXPECT_EQ(rep.ids(sl::TaskReport::State::Succeeded), (std::vector<int>{1, 2, 4})) << rep.summary();
  EXPECT_EQ(rep.failed(), (std::vector<int>{3})) << rep.summary();
  EXPECT_TRUE(rep.missing().empty()) << rep.summary();
  EXPECT_EQ(rep.toResubmit(), (std::vector<int>{3}));
  for (int t : {1, 2, 4}) EXPECT_EQ(slurp(out / ("task-" + std::to_string(t))), std::to_string(t) + " of 4\n");
  EXPECT_FALSE(fs::exists(out / "task-3"));

  std::vector<sl::StatusRecord> recs;
  for (const auto& t : rep.tasks) {
    ASSERT_TRUE(t.status) << "task " << t.task << ": " << t.detail;
    EXPECT_EQ(t.status->jobId, id);
    recs.push_back(*t.status);
  }
  EXPECT_EQ(rep.tasks[2].status->exitCode, 7);
  const int most = maxConcurrent(recs);
  std::printf("array job %s: at most %d of 4 tasks ran at once (cap 2)\n", id.c_str(), most);
  EXPECT_LE(most, 2) << "the %2 cap was not honoured";
  EXPECT_GE(most, 1);
  // Per-task logs: the failed task's stderr, and every task's stdout file.
  EXPECT_NE(slurp(sl::logPath(job.dir, 3, id, true)).find("task 3 fails on purpose"), std::string::npos);
  for (int t = 1; t <= 4; ++t) EXPECT_TRUE(fs::exists(sl::logPath(job.dir, t, id))) << "task " << t;

  // Fix the cause; run only the failed task again.
  testutil::writeFile(out / "fixed", "");
  const std::string id2 = sl::submit(job, rep.toResubmit());
  EXPECT_NE(id2, id);
  const sl::ArrayReport again = sl::wait(job, id2, rep.toResubmit(), quickWait());
  ASSERT_EQ(again.tasks.size(), 1u);
  EXPECT_TRUE(again.ok()) << again.summary();
  EXPECT_EQ(slurp(out / "task-3"), "3 of 4\n");
  const sl::ArrayReport all = sl::collect(job);
  EXPECT_TRUE(all.ok()) << all.summary();
  EXPECT_EQ(all.tasks[2].status->jobId, id2);
  EXPECT_EQ(all.tasks[0].status->jobId, id);  // the others were not run again
  const std::string log = slurp(job.dir / "submissions.log");
  EXPECT_NE(log.find(" job " + id + " tasks 1-4%2\n"), std::string::npos) << log;
  EXPECT_NE(log.find(" job " + id2 + " tasks 3%2\n"), std::string::npos) << log;
}

// A task cancelled while running records SIGTERM; one cancelled while pending is missing.
TEST_F(Cluster, CancelledTasksAreReported) {
  sl::ArrayJob job;
  job.dir = work_ / "job";
  job.tasks = 2;
  job.maxRunning = 1;
  job.partition = "oversubscribed";
  job.command = {"sleep", "120"};
  const std::string id = sl::submit(job);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(sl::startedPath(job.dir, 1)) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(sl::startedPath(job.dir, 1))) << "task 1 did not start within 60 s";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into its sleep
  const auto cancel = sl::run({"scancel", id});
  ASSERT_EQ(cancel.exitCode, 0) << cancel.err;
  const sl::ArrayReport rep = sl::wait(job, id, {}, quickWait());
  ASSERT_EQ(rep.tasks.size(), 2u);
  EXPECT_EQ(rep.failed(), (std::vector<int>{1})) << rep.summary();
  EXPECT_EQ(rep.missing(), (std::vector<int>{2})) << rep.summary();
  ASSERT_TRUE(rep.tasks[0].status);
  EXPECT_EQ(rep.tasks[0].status->signal, "TERM") << rep.summary();
  EXPECT_NE(rep.tasks[1].detail.find("never started"), std::string::npos) << rep.tasks[1].detail;
  EXPECT_EQ(rep.toResubmit(), (std::vector<int>{1, 2}));
}

// A small campaign through `tangle-bench --slurm` (2 problems x 4 seeds over 4 array tasks, at
// most 2 at once) against the same campaign run here in one process: the same runs, success
// counts and plans per seed. Then a lost shard is rerun alone with `tangle-bench resubmit`.
TEST_F(Cluster, BenchCampaignThroughSlurmMatchesTheLocalRun) {
  const std::string bench = std::string(TANGLE_BUILD_DIR) + "/bin/tangle-bench";
  const std::string args = " --problems takeout,changehole --runs 4 --seed 1 ";
  const fs::path local = work_ / "local", viaSlurm = work_ / "slurm";
  ASSERT_EQ(sh(bench + args + "--out " + local.string() + " > " + work_.string() + "/local.out 2> " + work_.string() +
               "/local.err"),
            0)
      << slurp(work_ / "local.err");
  const std::string slurmArgs = "--slurm --partition oversubscribed --tasks 4 --max-running 2 --cpus-per-task 1 --time 10 ";
  ASSERT_EQ(sh(bench + args + slurmArgs + "--out " + viaSlurm.string() + " > " + work_.string() + "/slurm.out 2> " +
               work_.string() + "/slurm.err"),
            0)
      << slurp(work_ / "slurm.err");
  EXPECT_EQ(slurp(work_ / "slurm.out"), slurp(viaSlurm / "table.md"));

  const auto sameAsLocal = [&]() -> nlohmann::json {
    EXPECT_EQ(benchcompare::results(viaSlurm), benchcompare::results(local));
    EXPECT_EQ(benchcompare::table(viaSlurm), benchcompare::table(local));
    EXPECT_EQ(benchcompare::csv(viaSlurm), benchcompare::csv(local));
    for (const char* p : {"takeout", "changehole"})
      EXPECT_EQ(benchcompare::omplLog(viaSlurm / (std::string(p) + ".log")), benchcompare::omplLog(local / (std::string(p) + ".log")));
    const auto res = nlohmann::json::parse(slurp(viaSlurm / "results.json"));
    EXPECT_EQ(res["runs"].size(), 8u);
    for (const auto& g : res["summary"]) std::printf("%s %s: %d/%d solved\n", g["problem"].get<std::string>().c_str(),
                                                     g["strategy"].get<std::string>().c_str(), g["successes"].get<int>(),
                                                     g["runs"].get<int>());
    for (const auto& r : res["runs"]) {
      const std::string plan = "runs/" + r["problem"].get<std::string>() + "-lazy-" + std::to_string(r["seed"].get<int>()) + "/plan.json";
      EXPECT_FALSE(slurp(local / plan).empty()) << plan;
      EXPECT_TRUE(slurp(viaSlurm / plan) == slurp(local / plan)) << plan << " differs between Slurm and the local run";
    }
    return res;
  };
  const auto res = sameAsLocal();
  ASSERT_TRUE(res["slurm"].is_object()) << res.dump();
  EXPECT_EQ(res["slurm"]["tasks"], 4);
  EXPECT_EQ(res["slurm"]["max_running"], 2);
  EXPECT_GT(res["slurm"]["submit_to_table_seconds"].get<double>(), 0);
  EXPECT_EQ(res["merged"].size(), 4u);

  // The array: every task ran its shard, at most two at once.
  sl::ArrayJob job;
  job.dir = viaSlurm / "slurm";
  job.tasks = 4;
  const sl::ArrayReport rep = sl::collect(job);
  EXPECT_TRUE(rep.ok()) << rep.summary();
  std::vector<sl::StatusRecord> recs;
  for (const auto& t : rep.tasks)
    if (t.status) recs.push_back(*t.status);
  ASSERT_EQ(recs.size(), 4u);
  EXPECT_LE(maxConcurrent(recs), 2);
  const std::string firstJob = recs[0].jobId;
  for (int k = 1; k <= 4; ++k)
    EXPECT_NE(slurp(viaSlurm / "shards" / std::to_string(k) / "shard.json").find("\"index\": " + std::to_string(k)),
              std::string::npos);

  // Shard 3 lost (its folder and exit status gone): one command reruns it alone and merges.
  fs::remove_all(viaSlurm / "shards" / "3");
  fs::remove(sl::statusPath(job.dir, 3));
  ASSERT_EQ(sh(bench + " resubmit " + viaSlurm.string() + " > " + work_.string() + "/again.out 2> " + work_.string() +
               "/again.err"),
            0)
      << slurp(work_ / "again.err");
  EXPECT_NE(slurp(work_ / "again.err").find("task(s) 3 of 4"), std::string::npos) << slurp(work_ / "again.err");
  sameAsLocal();
  const sl::ArrayReport after = sl::collect(job);
  ASSERT_TRUE(after.ok()) << after.summary();
  EXPECT_EQ(after.tasks[0].status->jobId, firstJob);  // not run again
  EXPECT_NE(after.tasks[2].status->jobId, firstJob);
}
