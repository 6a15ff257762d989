// bench/slurm without a cluster: the shard assignment (a partition of the runs, balanced overall
// and per problem and strategy, the documented round robin), task lists and time limits, the job
// script's text, and the script itself run by bash as Slurm would run one array task (status
// files, the SIGTERM record), sbatch/squeue output parsing, and submit/wait against stand-in
// sbatch/squeue scripts. tests/test_cluster.cpp runs the same code on a real Slurm.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bench/slurm.hpp"
#include "sim/error.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
namespace sl = tangle::slurm;
using testutil::slurp;
using testutil::writeFile;

namespace {

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const fs::path kRoot = fs::temp_directory_path() / ("tangle_slurm_test_" + std::to_string(::getpid()));

// Removes this process's scratch folder when the tests are done.
struct RemoveRoot {
  ~RemoveRoot() {
    std::error_code ec;
    fs::remove_all(kRoot, ec);
  }
} removeRoot;

fs::path freshDir(const std::string& name) {
  const fs::path d = kRoot / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<sl::RunId> campaign(int problems, int strategies, int seeds) {
  std::vector<sl::RunId> runs;
  for (int p = 0; p < problems; ++p)
    for (int s = 0; s < strategies; ++s)
      for (int k = 1; k <= seeds; ++k)
        runs.push_back({"problem" + std::to_string(p), s ? "eager" : "lazy", static_cast<std::uint64_t>(k)});
  return runs;
}

// The InputError message for `f`, or "" when it throws none.
template <class F>
std::string inputError(F f) {
  try {
    f();
  } catch (const tangle::InputError& e) {
    return e.what();
  }
  return "";
}

sl::ArrayJob basicJob(const fs::path& dir) {
  sl::ArrayJob j;
  j.dir = dir;
  j.tasks = 4;
  j.maxRunning = 2;
  j.command = {"/bin/true"};
  return j;
}

// Runs the job script as Slurm runs array task `task` of job 77; returns bash's exit code.
int runTask(const sl::ArrayJob& job, int task, const std::string& redirect = "") {
  return sh("cd " + job.dir.string() + " && SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
            " SLURM_ARRAY_JOB_ID=77 bash " + sl::scriptPath(job.dir).string() + " " + redirect);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Shards

TEST(SlurmShard, ParsesKOverN) {
  EXPECT_EQ(sl::parseShard("3/8"), (sl::Shard{3, 8}));
  EXPECT_EQ(sl::parseShard("1/1"), (sl::Shard{1, 1}));
  EXPECT_EQ(sl::toString(sl::Shard{5, 12}), "5/12");
  for (const char* bad : {"0/4", "5/4", "3", "3/", "/3", "a/b", "-1/4", "1/-4", "3/0", " 3/4", "3/4x", "", "1.5/4"}) {
    const std::string msg = inputError([&] { sl::parseShard(bad); });
    EXPECT_NE(msg.find("command line: --shard: "), std::string::npos) << "'" << bad << "' gave '" << msg << "'";
  }
}

TEST(SlurmShard, DocumentedRoundRobin) {
  // Position i goes to shard (i mod N) + 1 (bench/slurm.hpp, docs/cluster.md).
  EXPECT_EQ(sl::shardPositions(10, {1, 3}), (std::vector<std::size_t>{0, 3, 6, 9}));
  EXPECT_EQ(sl::shardPositions(10, {2, 3}), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(sl::shardPositions(10, {3, 3}), (std::vector<std::size_t>{2, 5, 8}));
  EXPECT_TRUE(sl::shardPositions(2, {4, 5}).empty());
  EXPECT_EQ(sl::shardOf(7, 3), 2);
  EXPECT_EQ(sl::shardOf(0, 1), 1);
  const auto runs = campaign(2, 1, 3);  // p0 1..3, p1 1..3
  EXPECT_EQ(sl::shardRuns(runs, {2, 4}), (std::vector<sl::RunId>{{"problem0", "lazy", 2}, {"problem1", "lazy", 3}}));
}

TEST(SlurmShard, PartitionBalancedOverallAndPerGroup) {
  const auto runs = campaign(4, 2, 7);  // 56 runs in tangle-bench's order
  for (int n = 1; n <= 60; ++n) {
    std::map<std::size_t, int> owner;
    std::size_t smallest = runs.size(), largest = 0;
    std::map<std::string, std::vector<int>> perGroup;  // (problem strategy) -> runs per shard
    for (int k = 1; k <= n; ++k) {
      const auto pos = sl::shardPositions(runs.size(), {k, n});
      ASSERT_TRUE(std::is_sorted(pos.begin(), pos.end()));
      smallest = std::min(smallest, pos.size());
      largest = std::max(largest, pos.size());
      for (std::size_t i : pos) {
        ASSERT_FALSE(owner.count(i)) << "run " << i << " in two shards (N=" << n << ")";
        owner[i] = k;
        ASSERT_EQ(sl::shardOf(i, n), k);
        auto& counts = perGroup[runs[i].scenario + " " + runs[i].strategy];
        counts.resize(static_cast<std::size_t>(n));
        ++counts[static_cast<std::size_t>(k - 1)];
      }
      const auto mine = sl::shardRuns(runs, {k, n});
      ASSERT_EQ(mine.size(), pos.size());
      for (std::size_t j = 0; j < pos.size(); ++j) EXPECT_EQ(mine[j], runs[pos[j]]);
    }
    EXPECT_EQ(owner.size(), runs.size()) << "N=" << n;
    EXPECT_LE(largest - smallest, 1u) << "N=" << n;
    for (auto& [group, counts] : perGroup) {
      counts.resize(static_cast<std::size_t>(n));
      const auto [lo, hi] = std::minmax_element(counts.begin(), counts.end());
      EXPECT_LE(*hi - *lo, 1) << group << ", N=" << n;
    }
  }
}

TEST(SlurmShard, RejectsARunListedTwice) {
  auto runs = campaign(1, 2, 3);
  runs.push_back(runs[1]);
  const std::string msg = inputError([&] { sl::shardRuns(runs, {1, 2}); });
  EXPECT_NE(msg.find("problem0 lazy seed 2 is listed twice"), std::string::npos) << msg;
}

TEST(SlurmShard, TasksFor) {
  EXPECT_EQ(sl::tasksFor(400, 10), 40);
  EXPECT_EQ(sl::tasksFor(401, 10), 41);
  EXPECT_EQ(sl::tasksFor(3, 10), 1);
  EXPECT_EQ(sl::tasksFor(0, 10), 1);
  EXPECT_THROW(sl::tasksFor(10, 0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Task lists and time limits

TEST(SlurmTaskList, ParseAndFormat) {
  EXPECT_EQ(sl::parseTaskList("3"), (std::vector<int>{3}));
  EXPECT_EQ(sl::parseTaskList("5,1-3,2"), (std::vector<int>{1, 2, 3, 5}));
  EXPECT_EQ(sl::parseTaskList("1-9:4"), (std::vector<int>{1, 5, 9}));
  EXPECT_EQ(sl::formatTaskList({5, 1, 2, 3, 9, 8, 3}), "1-3,5,8-9");
  EXPECT_EQ(sl::formatTaskList({}), "");
  EXPECT_EQ(sl::formatTaskList(sl::parseTaskList("1-3,5,8-9")), "1-3,5,8-9");
  for (const char* bad : {"", "0", "3-1", "a", "1,,2", "1-", "-2", "2:0", "1-3:x", "99999999999"}) {
    const std::string msg = inputError([&] { sl::parseTaskList(bad, "command line", "--resubmit"); });
    EXPECT_NE(msg.find("command line: --resubmit: "), std::string::npos) << "'" << bad << "' gave '" << msg << "'";
  }
}

TEST(SlurmTime, SlurmSyntax) {
  EXPECT_DOUBLE_EQ(*sl::parseTimeLimit("30"), 1800);
  EXPECT_DOUBLE_EQ(*sl::parseTimeLimit("1:30"), 90);
  EXPECT_DOUBLE_EQ(*sl::parseTimeLimit("2:00:00"), 7200);
  EXPECT_DOUBLE_EQ(*sl::parseTimeLimit("1-0"), 86400);
  EXPECT_DOUBLE_EQ(*sl::parseTimeLimit("1-2:3"), 86400 + 7200 + 180);
  EXPECT_DOUBLE_EQ(*sl::parseTimeLimit("1-2:3:4"), 86400 + 7200 + 180 + 4);
  EXPECT_FALSE(sl::parseTimeLimit("UNLIMITED").has_value());
  for (const char* bad : {"1h", "-5", "1:2:3:4", "0", "0:00", "", "1-", "abc", "1:2:3-4"}) {
    const std::string msg = inputError([&] { sl::parseTimeLimit(bad); });
    EXPECT_NE(msg.find("command line: --time: "), std::string::npos) << "'" << bad << "' gave '" << msg << "'";
  }
}

// ---------------------------------------------------------------------------------------------
// The job script

TEST(SlurmScript, TextCarriesTheOptions) {
  sl::ArrayJob j = basicJob("/scratch/bench/job");
  j.partition = "short";
  j.time = "0:30:00";
  j.cpusPerTask = 2;
  j.memory = "4G";
  j.extraOptions = {"--account=lab"};
  const std::string s = sl::scriptText(j);
  for (const char* line : {"#!/bin/bash\n", "\n#SBATCH --job-name=tangle-bench\n", "\n#SBATCH --array=1-4%2\n",
                           "\n#SBATCH --output=/scratch/bench/job/logs/task-%a.job-%A.out\n",
                           "\n#SBATCH --error=/scratch/bench/job/logs/task-%a.job-%A.err\n",
                           "\n#SBATCH --chdir=/scratch/bench/job\n", "\n#SBATCH --partition=short\n",
                           "\n#SBATCH --time=0:30:00\n", "\n#SBATCH --cpus-per-task=2\n", "\n#SBATCH --mem=4G\n",
                           "\n#SBATCH --account=lab\n", "\n/bin/true\nrc=$?\n"})
    EXPECT_NE(s.find(line), std::string::npos) << "missing '" << line << "' in\n" << s;
  // Every #SBATCH line comes before the first command (sbatch stops reading them there).
  const auto firstCommand = s.find("\nset -u\n");
  ASSERT_NE(firstCommand, std::string::npos);
  EXPECT_EQ(s.find("#SBATCH", firstCommand), std::string::npos);

  sl::ArrayJob plain = basicJob("/scratch/bench/job");
  plain.maxRunning = 0;
  const std::string p = sl::scriptText(plain);
  EXPECT_NE(p.find("\n#SBATCH --array=1-4\n"), std::string::npos) << p;
  for (const char* absent : {"--partition", "--time", "--cpus-per-task", "--mem="})
    EXPECT_EQ(p.find(absent), std::string::npos) << absent;
}

TEST(SlurmScript, RejectsWhatSbatchCannotCarry) {
  const auto field = [](auto change) {
    sl::ArrayJob j = basicJob("/scratch/job");
    change(j);
    return inputError([&] { sl::validate(j); });
  };
  EXPECT_EQ(field([](sl::ArrayJob&) {}), "");
  EXPECT_NE(field([](sl::ArrayJob& j) { j.partition = "a b"; }).find("--partition"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.time = "2h"; }).find("--time"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.memory = "lots"; }).find("--mem"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.maxRunning = -1; }).find("--max-running"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.tasks = 0; }).find("--tasks"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.name = "my job"; }).find("--job-name"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.dir = "relative/job"; }).find("not an absolute path"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.dir = "/scratch/100%"; }).find("'%'"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.dir = "/scratch/my job"; }).find("whitespace"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.command.clear(); }).find("no command"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.extraOptions = {"--comment=a b"}; }).find("sbatch option"), std::string::npos);
  EXPECT_NE(field([](sl::ArrayJob& j) { j.extraOptions = {"account=lab"}; }).find("sbatch option"), std::string::npos);
}

TEST(SlurmScript, RunsOneArrayTaskAndRecordsItsStatus) {
  sl::ArrayJob j = basicJob(freshDir("script"));
  const fs::path out = j.dir / "out";
  // Quotes, spaces and placeholders must reach the command intact; the exit code is the task's.
  j.command = {"/bin/bash", "-c", R"(printf '%s|' "$@" > "$0-$1"; exit $(( $1 == 3 ? 5 : 0 )))", out.string(),
               "{task}", "it's", "a b", "x{task}y{tasks}", "$HOME", "{tasks}"};
  sl::writeScript(j);
  ASSERT_EQ(runTask(j, 2), 0);
  EXPECT_EQ(slurp(out.string() + "-2"), "2|it's|a b|x2y4|$HOME|4|");
  auto st = sl::parseStatus(slurp(sl::statusPath(j.dir, 2)));
  ASSERT_TRUE(st) << slurp(sl::statusPath(j.dir, 2));
  EXPECT_EQ(st->jobId, "77");
  EXPECT_EQ(st->task, 2);
  EXPECT_EQ(st->exitCode, 0);
  EXPECT_EQ(st->signal, "none");
  EXPECT_GE(st->end, st->start);
  EXPECT_GT(st->start, 1.6e9);  // epoch seconds
  EXPECT_TRUE(sl::parseStatus(slurp(sl::startedPath(j.dir, 2))));

  ASSERT_EQ(runTask(j, 3), 5);
  st = sl::parseStatus(slurp(sl::statusPath(j.dir, 3)));
  ASSERT_TRUE(st);
  EXPECT_EQ(st->exitCode, 5);

  // Not an array task: refuses to run, records nothing.
  EXPECT_NE(sh("bash " + sl::scriptPath(j.dir).string() + " 2>/dev/null"), 0);
  EXPECT_FALSE(fs::exists(sl::statusPath(j.dir, 0)));

  const auto rep = sl::collect(j);
  EXPECT_EQ(rep.ids(sl::TaskReport::State::Succeeded), (std::vector<int>{2}));
  EXPECT_EQ(rep.failed(), (std::vector<int>{3}));
  EXPECT_EQ(rep.missing(), (std::vector<int>{1, 4}));
  EXPECT_EQ(rep.toResubmit(), (std::vector<int>{1, 3, 4}));
  EXPECT_FALSE(rep.ok());
  const std::string sum = rep.summary();
  EXPECT_NE(sum.find("1/4 tasks succeeded"), std::string::npos) << sum;
  EXPECT_NE(sum.find("failed: 3 (exit 5"), std::string::npos) << sum;
  EXPECT_NE(sum.find("missing: 1 (never started), 4 (never started)"), std::string::npos) << sum;
}

TEST(SlurmScript, SigtermIsRecorded) {
  // Slurm ends a task (time limit, scancel) with SIGTERM to all its processes, SIGKILL later.
  sl::ArrayJob j = basicJob(freshDir("sigterm"));
  j.command = {"sleep", "30"};
  sl::writeScript(j);
  const std::string started = sl::startedPath(j.dir, 1).string();
  // In a session of its own (setsid), so that the kill reaches the script and its sleep.
  const int rc = sh("bash -c " + sl::shellQuote("cd " + j.dir.string() +
                                                " || exit 9; SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_JOB_ID=77 setsid bash job.sh & " +
                                                "pid=$!; for i in $(seq 100); do [ -e " + started +
                                                " ] && break; sleep 0.05; done; sleep 0.2; " +
                                                "kill -TERM -- -$pid; wait $pid"));
  EXPECT_EQ(rc, 143);
  const auto st = sl::parseStatus(slurp(sl::statusPath(j.dir, 1)));
  ASSERT_TRUE(st) << "no status after SIGTERM";
  EXPECT_EQ(st->signal, "TERM");
  const auto rep = sl::collect(j, {1});
  ASSERT_EQ(rep.tasks.size(), 1u);
  EXPECT_EQ(rep.tasks[0].state, sl::TaskReport::State::Failed);
  EXPECT_NE(rep.tasks[0].detail.find("SIGTERM"), std::string::npos) << rep.tasks[0].detail;
}

// ---------------------------------------------------------------------------------------------
// Parsing Slurm's output

TEST(SlurmParse, JobId) {
  EXPECT_EQ(sl::parseJobId("123\n"), "123");
  EXPECT_EQ(sl::parseJobId("123;cluster\n"), "123");
  EXPECT_EQ(sl::parseJobId("sbatch: warning: something\n456\n"), "456");
  for (const char* bad : {"", "\n", "Submitted batch job 12\n", "12a\n", ";cluster"})
    EXPECT_THROW(sl::parseJobId(bad), sl::Error) << "'" << bad << "'";
}

TEST(SlurmParse, Queue) {
  const auto q = sl::parseQueue("12|1|RUNNING|None\n12|3|PENDING|JobArrayTaskLimit\n\n13|N/A|PENDING|Priority\n");
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q[0].jobId, "12");
  EXPECT_EQ(q[0].task, 1);
  EXPECT_EQ(q[0].state, "RUNNING");
  EXPECT_EQ(q[1].task, 3);
  EXPECT_EQ(q[1].reason, "JobArrayTaskLimit");
  EXPECT_EQ(q[2].task, 0);
  EXPECT_TRUE(sl::parseQueue("").empty());
  EXPECT_THROW(sl::parseQueue("JOBID PARTITION NAME\n"), sl::Error);
  EXPECT_TRUE(sl::isFinalState("COMPLETED"));
  EXPECT_TRUE(sl::isFinalState("TIMEOUT"));
  EXPECT_TRUE(sl::isFinalState("CANCELLED"));
  EXPECT_FALSE(sl::isFinalState("COMPLETING"));
  EXPECT_FALSE(sl::isFinalState("PENDING"));
  EXPECT_FALSE(sl::isFinalState("RUNNING"));
}

TEST(SlurmParse, Status) {
  const auto r = sl::parseStatus("job=9 task=4 exit=0 signal=none host=node17 start=1700000000.25 end=1700000003.5\n");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->jobId, "9");
  EXPECT_EQ(r->task, 4);
  EXPECT_EQ(r->host, "node17");
  EXPECT_DOUBLE_EQ(r->end - r->start, 3.25);
  EXPECT_EQ(sl::parseStatus("job=9 task=4 exit=-1 signal=none host=h start=1 end=1")->exitCode, -1);
  for (const char* bad : {"", "job=9 task=4 exit=0 signal=none host=h start=1",  // no end
                          "job=9 task=x exit=0 signal=none host=h start=1 end=2",
                          "job=9 task=4 exit=0x signal=none host=h start=1 end=2", "garbage",
                          "job=9 task=4 exit=0 signal=none host=h start=1 end=2\njob=9"})
    EXPECT_FALSE(sl::parseStatus(bad)) << "'" << bad << "'";
}

// ---------------------------------------------------------------------------------------------
// submit / wait against stand-ins for sbatch and squeue

TEST(SlurmSubmit, CallsSbatchAndResubmitsOnlyTheGivenTasks) {
  const fs::path d = freshDir("submit");
  sl::ArrayJob j = basicJob(d / "job");
  const fs::path fake = d / "sbatch", args = d / "args";
  writeFile(fake, "#!/bin/bash\necho \"$*\" >> " + args.string() + "\necho '42;cluster'\n");
  fs::permissions(fake, fs::perms::owner_all);
  EXPECT_EQ(sl::submit(j, {}, fake.string()), "42");
  EXPECT_EQ(slurp(args), "--parsable " + (j.dir / "job.sh").string() + "\n");
  ASSERT_TRUE(fs::exists(sl::scriptPath(j.dir)));
  EXPECT_EQ(slurp(sl::scriptPath(j.dir)), sl::scriptText(j));

  // Tasks 1 and 3 ran; resubmitting 2 and 4 must keep their records and drop 2's and 4's.
  for (int t : {1, 2, 3, 4})
    writeFile(sl::statusPath(j.dir, t), "job=42 task=" + std::to_string(t) + " exit=" + (t % 2 ? "0" : "1") +
                                            " signal=none host=h start=1 end=2\n");
  fs::remove(args);
  EXPECT_EQ(sl::submit(j, {4, 2}, fake.string()), "42");
  EXPECT_EQ(slurp(args), "--parsable --array=2,4%2 " + (j.dir / "job.sh").string() + "\n");
  EXPECT_TRUE(fs::exists(sl::statusPath(j.dir, 1)));
  EXPECT_FALSE(fs::exists(sl::statusPath(j.dir, 2)));
  EXPECT_TRUE(fs::exists(sl::statusPath(j.dir, 3)));
  EXPECT_FALSE(fs::exists(sl::statusPath(j.dir, 4)));
  const std::string log = slurp(j.dir / "submissions.log");
  EXPECT_NE(log.find(" job 42 tasks 1-4%2\n"), std::string::npos) << log;
  EXPECT_NE(log.find(" job 42 tasks 2,4%2\n"), std::string::npos) << log;

  EXPECT_EQ(sl::resubmitCommand(j, {4, 2}), "sbatch --array=2,4%2 " + (j.dir / "job.sh").string());

  EXPECT_NE(inputError([&] { sl::submit(j, {5}, fake.string()); }).find("task 5 is not one of the job's tasks 1-4"),
            std::string::npos);

  writeFile(fake, "#!/bin/bash\necho 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  try {
    sl::submit(j, {}, fake.string());
    ADD_FAILURE() << "a failing sbatch must throw";
  } catch (const sl::Error& e) {
    EXPECT_NE(std::string(e.what()).find("invalid partition specified: nope"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sl::submit(j, {}, (d / "no-such-sbatch").string()), sl::Error);
}

TEST(SlurmWait, SqueueAndStatusFiles) {
  const fs::path d = freshDir("wait");
  sl::ArrayJob j = basicJob(d / "job");
  sl::writeScript(j);
  // A stand-in squeue that prints the file `queue` (and counts its calls).
  const fs::path squeue = d / "squeue", queue = d / "queue", calls = d / "calls";
  writeFile(squeue, "#!/bin/bash\necho x >> " + calls.string() + "\n[ -e " + queue.string() + " ] && cat " +
                        queue.string() + " || { echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1; }\n");
  fs::permissions(squeue, fs::perms::owner_all);
  sl::WaitOptions o;
  o.squeue = squeue.string();
  o.pollMin = o.pollMax = 0.05;
  o.settle = 0.3;
  o.timeout = 20;

  // All four wrote their status: no squeue call needed.
  for (int t = 1; t <= 4; ++t)
    writeFile(sl::statusPath(j.dir, t), "job=7 task=" + std::to_string(t) + " exit=0 signal=none host=h start=1 end=2\n");
  auto rep = sl::wait(j, "7", {}, o);
  EXPECT_TRUE(rep.ok()) << rep.summary();
  EXPECT_FALSE(fs::exists(calls));

  // Task 4's record is from another job; squeue shows it cancelled while pending, task 3 running
  // then gone with a TERM record.
  writeFile(sl::statusPath(j.dir, 4), "job=6 task=4 exit=0 signal=none host=h start=1 end=2\n");
  writeFile(queue, "8|3|RUNNING|None\n8|4|CANCELLED|None\n");
  fs::remove(sl::statusPath(j.dir, 3));
  for (int t : {1, 2})
    writeFile(sl::statusPath(j.dir, t), "job=8 task=" + std::to_string(t) + " exit=0 signal=none host=h start=1 end=2\n");
  sl::WaitOptions slow = o;
  slow.timeout = 0.5;
  rep = sl::wait(j, "8", {}, slow);
  EXPECT_TRUE(rep.timedOut);
  EXPECT_EQ(rep.ids(sl::TaskReport::State::Unfinished), (std::vector<int>{3}));
  EXPECT_EQ(rep.missing(), (std::vector<int>{4}));
  EXPECT_NE(rep.summary().find("Slurm state CANCELLED"), std::string::npos) << rep.summary();

  writeFile(sl::statusPath(j.dir, 3), "job=8 task=3 exit=143 signal=TERM host=h start=1 end=2\n");
  writeFile(queue, "8|3|CANCELLED|None\n8|4|CANCELLED|None\n");
  rep = sl::wait(j, "8", {}, o);
  EXPECT_FALSE(rep.timedOut);
  EXPECT_EQ(rep.failed(), (std::vector<int>{3}));
  EXPECT_EQ(rep.missing(), (std::vector<int>{4}));
  EXPECT_EQ(rep.toResubmit(), (std::vector<int>{3, 4}));

  // The controller forgot the job: over; the missing task is reported, not waited for.
  fs::remove(queue);
  rep = sl::wait(j, "8", {4}, o);
  EXPECT_EQ(rep.missing(), (std::vector<int>{4}));
  EXPECT_FALSE(rep.timedOut);

  // squeue failing for good is an error, not a silent "done".
  writeFile(squeue, "#!/bin/bash\necho 'squeue: error: Unable to contact slurm controller' >&2\nexit 1\n");
  o.squeueRetries = 3;
  try {
    sl::wait(j, "8", {4}, o);
    ADD_FAILURE() << "a failing squeue must throw";
  } catch (const sl::Error& e) {
    EXPECT_NE(std::string(e.what()).find("Unable to contact slurm controller"), std::string::npos) << e.what();
  }
}
