#pragma once
// Slurm job arrays for the benchmark (docs/cluster.md), independent of tangle-bench's internals:
//  - shards: which of an ordered list of runs belong to shard K of N;
//  - the sbatch script of a job array (one array task per shard, a %M cap, per-task logs, and an
//    exit-status file per task, because the accounting sacct needs is often absent);
//  - submitting it (sbatch --parsable), waiting for it (squeue + the status files), reporting the
//    failed and missing tasks, and resubmitting only a given list of tasks.
// Bad options throw tangle::InputError("command line", "--flag", why); Slurm refusing or failing
// throws slurm::Error with the command's own message.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tangle::slurm {

// Slurm (or running one of its commands) failed: a run-time failure, not bad input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Shards

// One benchmark run: what tangle-bench's run list is made of.
struct RunId {
  std::string scenario, strategy;
  std::uint64_t seed = 0;
  bool operator==(const RunId&) const = default;
};

// Shard `index` of `count`, 1-based (the array task id is the shard index).
struct Shard {
  int index = 1, count = 1;
  bool operator==(const Shard&) const = default;
};

// "K/N" with 1 <= K <= N; throws InputError(where, field, ...) otherwise.
Shard parseShard(const std::string& text, const std::string& where = "command line",
                 const std::string& field = "--shard");
std::string toString(const Shard& s);  // "K/N"

// The assignment, fixed for good (shard folders of different versions must merge): the run at
// 0-based position i of the ordered run list belongs to shard (i mod N) + 1. Round robin, so
// every shard gets within one run of the same count, and, since tangle-bench orders runs by
// scenario, then strategy, then seed, within one run of the same count of every (scenario,
// strategy) group: a slow problem's runs spread over all shards instead of filling the last ones.
int shardOf(std::size_t position, int count);
// Positions (ascending) of shard s among `runs` runs.
std::vector<std::size_t> shardPositions(std::size_t runs, const Shard& s);
// The runs of shard s, in their order. Throws InputError(where, "runs", ...) when the list holds
// a run twice (a merge could not tell the two apart).
std::vector<RunId> shardRuns(const std::vector<RunId>& runs, const Shard& s,
                             const std::string& where = "command line");
// Tasks for `runs` runs at `runsPerTask` each (ceil), at least 1.
int tasksFor(std::size_t runs, int runsPerTask);

// ---------------------------------------------------------------------------------------------
// Task-id lists in sbatch --array syntax ("1-3,5,8-9")

// Parses "2", "1-4", "1,3,5-7" (ids >= 1, ranges ascending); sorted, without duplicates.
std::vector<int> parseTaskList(const std::string& text, const std::string& where = "command line",
                               const std::string& field = "--tasks");
// Sorted, duplicates dropped, consecutive ids joined: {5,1,2,3} -> "1-3,5".
std::string formatTaskList(std::vector<int> ids);

// Slurm's time syntax (--time): "M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S", or
// "UNLIMITED"/"INFINITE" (nullopt). Throws InputError(where, field, ...) on anything else.
std::optional<double> parseTimeLimit(const std::string& text, const std::string& where = "command line",
                                     const std::string& field = "--time");

// ---------------------------------------------------------------------------------------------
// The job array

// In `command`, an argument's "{task}" becomes the array task id (the shard index) and
// "{tasks}" the task count, e.g. {"tangle-bench", ..., "--shard", "{task}/{tasks}"}.
struct ArrayJob {
  std::filesystem::path dir;       // job folder (shared file system): job.sh, logs/, status/
  std::vector<std::string> command;  // what each task runs (argv, no shell)
  int tasks = 1;                   // array tasks 1..tasks
  int maxRunning = 0;              // the %M cap; 0: none
  std::string name = "tangle-bench";  // --job-name
  std::string partition;           // --partition; "": the cluster's default
  std::string time;                // --time per task; "": the partition's default
  int cpusPerTask = 0;             // --cpus-per-task; 0: Slurm's default (1)
  std::string memory;              // --mem per task, e.g. "4G"; "": the default
  std::filesystem::path workdir;   // --chdir; "": dir
  std::vector<std::string> extraOptions;  // further "#SBATCH" options, e.g. "--account=lab"
};

// Throws InputError("command line", "--partition" / "--time" / ..., why) for options Slurm would
// reject or that the script cannot carry safely (whitespace, quotes or '%' in paths).
void validate(const ArrayJob& job);

// Where things land in the job folder.
std::filesystem::path scriptPath(const std::filesystem::path& dir);                    // dir/job.sh
std::filesystem::path statusPath(const std::filesystem::path& dir, int task);          // dir/status/task-K.exit
std::filesystem::path startedPath(const std::filesystem::path& dir, int task);         // dir/status/task-K.started
std::filesystem::path logPath(const std::filesystem::path& dir, int task, const std::string& jobId,
                              bool stderrLog = false);                                 // dir/logs/task-K.job-J.out|err

// The job script's text (validated). Each task records, before and after the command, one
// status line "job=J task=K exit=E signal=S host=H start=T0 end=T1" (epoch seconds) in
// status/task-K.exit (written atomically; `signal` is TERM when Slurm ended the task: time
// limit, scancel, preemption).
std::string scriptText(const ArrayJob& job);
// Writes dir/job.sh (and logs/, status/); returns its path. `dir` must be absolute.
std::filesystem::path writeScript(const ArrayJob& job);

// Shell word for `s` (single-quoted unless plainly safe).
std::string shellQuote(const std::string& s);

// ---------------------------------------------------------------------------------------------
// Commands

struct CommandResult {
  int exitCode = -1;  // -1: did not exit normally (signal)
  std::string out, err;
};
// Runs argv (PATH lookup, no shell) and captures its output. Throws Error if it cannot start.
CommandResult run(const std::vector<std::string>& argv);

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER". Throws Error on anything else.
std::string parseJobId(const std::string& sbatchOutput);

// Submits the job (writes its script when absent) and returns the array job id. `only`: submit
// just these task ids (resubmission; the cap still applies); empty: all of 1..tasks. The status
// files of the submitted tasks are removed first, so what `wait` then reads is this attempt's.
// Every submission is appended to dir/submissions.log. `sbatch` is the command to call.
std::string submit(const ArrayJob& job, const std::vector<int>& only = {},
                   const std::string& sbatch = "sbatch");

// The command that runs `tasks` of the job again by hand, e.g. "sbatch --array=3,5%2 DIR/job.sh"
// (what submit(job, tasks) does, without its bookkeeping).
std::string resubmitCommand(const ArrayJob& job, const std::vector<int>& tasks);

// One line of `squeue --array --noheader --format=%F|%K|%T|%r`.
struct QueueEntry {
  std::string jobId;  // the array job id (%F)
  int task = 0;       // array task id (%K); 0 when not a single task
  std::string state;  // PENDING, RUNNING, COMPLETING, COMPLETED, FAILED, TIMEOUT, ...
  std::string reason;
};
std::vector<QueueEntry> parseQueue(const std::string& squeueOutput);
// Whether a Slurm job state is final (the task will not run again on its own).
bool isFinalState(const std::string& state);

// A status line as the job script writes it; nullopt if `text` is not one.
struct StatusRecord {
  std::string jobId, host, signal;
  int task = 0, exitCode = -1;
  double start = 0, end = 0;  // epoch seconds on the node's clock
};
std::optional<StatusRecord> parseStatus(const std::string& text);

// ---------------------------------------------------------------------------------------------
// Waiting and reporting

struct TaskReport {
  enum class State { Succeeded, Failed, Missing, Unfinished };
  int task = 0;
  State state = State::Missing;
  std::optional<StatusRecord> status;  // the task's status line, when it wrote one
  std::string slurmState;              // the last state squeue showed ("" if never seen)
  std::string detail;                  // one line: why failed / missing
};

struct ArrayReport {
  std::string jobId;  // the submission waited for ("" for collect())
  std::vector<TaskReport> tasks;
  bool timedOut = false;
  std::vector<int> ids(TaskReport::State s) const;
  std::vector<int> failed() const { return ids(TaskReport::State::Failed); }
  std::vector<int> missing() const { return ids(TaskReport::State::Missing); }
  // Failed, missing and unfinished tasks: what a resubmission should run again.
  std::vector<int> toResubmit() const;
  bool ok() const { return toResubmit().empty(); }
  // "4/4 tasks succeeded" or "2/4 tasks succeeded; failed: 3 (exit 7); missing: 4 (...)".
  std::string summary() const;
};

struct WaitOptions {
  double pollMin = 0.5, pollMax = 30;  // s between squeue calls: grows from min to max
  double timeout = 0;                  // s; 0: wait for ever
  double settle = 10;                  // s to wait for status files once squeue shows the job over
                                       // (a shared file system can lag behind the scheduler)
  int squeueRetries = 10;              // consecutive squeue failures tolerated
  std::string squeue = "squeue";
  // Called after every poll with the squeue lines of the job (may be empty).
  std::function<void(const std::vector<QueueEntry>&, int done, int total)> progress;
};

// Waits until every task in `tasks` (empty: 1..job.tasks) of array job `jobId` has written its
// status or left the queue, and reports them. Throws Error if squeue keeps failing.
ArrayReport wait(const ArrayJob& job, const std::string& jobId, std::vector<int> tasks = {},
                 const WaitOptions& options = {});
// Reports the tasks from their status files alone (no Slurm; e.g. after --no-wait).
ArrayReport collect(const ArrayJob& job, std::vector<int> tasks = {});

}  // namespace tangle::slurm
