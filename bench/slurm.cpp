#include "bench/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "sim/error.hpp"

extern char** environ;

namespace tangle::slurm {

namespace fs = std::filesystem;

namespace {

// Task ids and counts beyond this are typing mistakes, not campaigns (Slurm's own default
// MaxArraySize is 1001).
constexpr long kMaxTaskId = 10'000'000;
constexpr long kMaxListLength = 1'000'000;

[[noreturn]] void bad(const std::string& where, const std::string& field, const std::string& why) {
  throw InputError(where, field, why);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string oneLine(std::string s) {
  s = trim(s);
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// Non-negative decimal integer without sign or spaces, at most `max`; nullopt otherwise.
std::optional<long> parseCount(const std::string& s, long max) {
  if (s.empty() || s.size() > 12) return std::nullopt;
  long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  if (v > max) return std::nullopt;
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A path the script can carry in "#SBATCH" lines and Slurm's filename patterns unharmed.
void checkPath(const fs::path& p, const std::string& field) {
  const std::string s = p.string();
  if (s.empty()) bad("command line", field, "empty path");
  if (!p.is_absolute()) bad("command line", field, "'" + s + "' is not an absolute path (the tasks run elsewhere)");
  for (char c : s)
    if (std::isspace(static_cast<unsigned char>(c)) || c == '%' || c == '\'' || c == '"' || c == '\\')
      bad("command line", field,
          "'" + s + "' holds whitespace, a quote, a backslash or '%', which sbatch's options cannot carry");
}

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::vector<int> allTasks(int n) {
  std::vector<int> v;
  for (int i = 1; i <= n; ++i) v.push_back(i);
  return v;
}

std::vector<int> normalized(std::vector<int> ids, const ArrayJob& job) {
  if (ids.empty()) return allTasks(job.tasks);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  for (int id : ids)
    if (id < 1 || id > job.tasks)
      bad("command line", "tasks",
          "task " + std::to_string(id) + " is not one of the job's tasks 1-" + std::to_string(job.tasks));
  return ids;
}

// The latest status line of `task`; with `jobId`, only one written by that array job.
std::optional<StatusRecord> readStatus(const fs::path& dir, int task, const std::string& jobId) {
  auto rec = parseStatus(readFile(statusPath(dir, task)));
  if (!rec || rec->task != task) return std::nullopt;
  if (!jobId.empty() && rec->jobId != jobId) return std::nullopt;
  return rec;
}

std::string signalName(const std::string& s) { return s == "none" ? "" : "SIG" + s; }

TaskReport reportOf(const fs::path& dir, int task, const std::optional<StatusRecord>& status,
                    const std::string& slurmState, bool unfinished) {
  TaskReport t;
  t.task = task;
  t.status = status;
  t.slurmState = slurmState;
  const std::string slurm = slurmState.empty() ? "" : "; Slurm state " + slurmState;
  if (status) {
    if (status->exitCode == 0 && signalName(status->signal).empty()) {
      t.state = TaskReport::State::Succeeded;
    } else {
      t.state = TaskReport::State::Failed;
      t.detail = signalName(status->signal).empty()
                     ? "exit " + std::to_string(status->exitCode)
                     : "ended by " + signalName(status->signal) + " (time limit, scancel or preemption)";
      t.detail += " on " + status->host + slurm;
    }
    return t;
  }
  if (unfinished) {
    t.state = TaskReport::State::Unfinished;
    t.detail = "still " + (slurmState.empty() ? std::string("queued") : slurmState) + " when the wait timed out";
    return t;
  }
  t.state = TaskReport::State::Missing;
  const auto started = parseStatus(readFile(startedPath(dir, task)));
  if (started)
    t.detail = "started on " + started->host + " (job " + started->jobId +
               ") but recorded no exit status: killed (time limit, memory, node failure?)" + slurm;
  else
    t.detail = "never started" + slurm;
  return t;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Shards

Shard parseShard(const std::string& text, const std::string& where, const std::string& field) {
  const auto slash = text.find('/');
  const auto k = parseCount(text.substr(0, slash), kMaxTaskId);
  const auto n = slash == std::string::npos ? std::nullopt : parseCount(text.substr(slash + 1), kMaxTaskId);
  if (!k || !n) bad(where, field, "'" + text + "' is not K/N (e.g. 3/8)");
  if (*n < 1 || *k < 1 || *k > *n) bad(where, field, "'" + text + "': need 1 <= K <= N");
  return {static_cast<int>(*k), static_cast<int>(*n)};
}

std::string toString(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

int shardOf(std::size_t position, int count) {
  if (count < 1) throw std::invalid_argument("shardOf: count must be >= 1");
  return static_cast<int>(position % static_cast<std::size_t>(count)) + 1;
}

std::vector<std::size_t> shardPositions(std::size_t runs, const Shard& s) {
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw std::invalid_argument("shardPositions: bad shard");
  std::vector<std::size_t> p;
  for (std::size_t i = static_cast<std::size_t>(s.index - 1); i < runs; i += static_cast<std::size_t>(s.count))
    p.push_back(i);
  return p;
}

std::vector<RunId> shardRuns(const std::vector<RunId>& runs, const Shard& s, const std::string& where) {
  std::set<std::tuple<std::string, std::string, std::uint64_t>> seen;
  for (const RunId& r : runs)
    if (!seen.emplace(r.scenario, r.strategy, r.seed).second)
      bad(where, "runs", "run " + r.scenario + " " + r.strategy + " seed " + std::to_string(r.seed) + " is listed twice");
  std::vector<RunId> mine;
  for (std::size_t i : shardPositions(runs.size(), s)) mine.push_back(runs[i]);
  return mine;
}

int tasksFor(std::size_t runs, int runsPerTask) {
  if (runsPerTask < 1) throw std::invalid_argument("tasksFor: runsPerTask must be >= 1");
  const std::size_t per = static_cast<std::size_t>(runsPerTask);
  return static_cast<int>(std::max<std::size_t>(1, (runs + per - 1) / per));
}

// ---------------------------------------------------------------------------------------------
// Task lists, time limits

std::vector<int> parseTaskList(const std::string& text, const std::string& where, const std::string& field) {
  std::vector<int> ids;
  const std::string t = trim(text);
  if (t.empty()) bad(where, field, "empty task list");
  for (const std::string& item : split(t, ',')) {
    const auto why = "'" + item + "' in '" + text + "' is not a task id or range (e.g. 1-3,5,7-11:2)";
    std::string range = item, step = "1";
    if (const auto colon = item.find(':'); colon != std::string::npos) {
      range = item.substr(0, colon);
      step = item.substr(colon + 1);
    }
    const auto dash = range.find('-');
    const auto a = parseCount(range.substr(0, dash), kMaxTaskId);
    const auto b = dash == std::string::npos ? a : parseCount(range.substr(dash + 1), kMaxTaskId);
    const auto st = parseCount(step, kMaxTaskId);
    if (!a || !b || !st || *st < 1) bad(where, field, why);
    if (*a < 1) bad(where, field, "task ids start at 1 ('" + item + "')");
    if (*b < *a) bad(where, field, "range '" + item + "' runs backwards");
    if ((*b - *a) / *st + static_cast<long>(ids.size()) > kMaxListLength) bad(where, field, "list too long");
    for (long v = *a; v <= *b; v += *st) ids.push_back(static_cast<int>(v));
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::string formatTaskList(std::vector<int> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string s;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(ids[i]);
    if (j > i) {
      s += '-';
      s += std::to_string(ids[j]);
    }
    i = j + 1;
  }
  return s;
}

std::optional<double> parseTimeLimit(const std::string& text, const std::string& where, const std::string& field) {
  if (text == "UNLIMITED" || text == "INFINITE" || text == "unlimited" || text == "infinite") return std::nullopt;
  static const std::regex dhms(R"(^(\d{1,6})-(\d{1,2})(?::(\d{1,2})(?::(\d{1,2}))?)?$)");
  static const std::regex hms(R"(^(\d{1,7})(?::(\d{1,2})(?::(\d{1,2}))?)?$)");
  std::smatch m;
  auto num = [&](int i) { return m[i].matched ? std::stod(m[i].str()) : 0.0; };
  double secs = 0;
  if (std::regex_match(text, m, dhms)) {
    secs = num(1) * 86400 + num(2) * 3600 + num(3) * 60 + num(4);
  } else if (std::regex_match(text, m, hms)) {
    // "M", "M:S", "H:M:S"
    if (!m[2].matched) secs = num(1) * 60;
    else if (!m[3].matched) secs = num(1) * 60 + num(2);
    else secs = num(1) * 3600 + num(2) * 60 + num(3);
  } else {
    bad(where, field, "'" + text + "' is not a Slurm time (M, M:S, H:M:S, D-H, D-H:M, D-H:M:S or UNLIMITED)");
  }
  if (secs <= 0) bad(where, field, "'" + text + "' is no time at all");
  return secs;
}

// ---------------------------------------------------------------------------------------------
// The script

fs::path scriptPath(const fs::path& dir) { return dir / "job.sh"; }
fs::path statusPath(const fs::path& dir, int task) { return dir / "status" / ("task-" + std::to_string(task) + ".exit"); }
fs::path startedPath(const fs::path& dir, int task) {
  return dir / "status" / ("task-" + std::to_string(task) + ".started");
}
fs::path logPath(const fs::path& dir, int task, const std::string& jobId, bool stderrLog) {
  return dir / "logs" / ("task-" + std::to_string(task) + ".job-" + jobId + (stderrLog ? ".err" : ".out"));
}

std::string shellQuote(const std::string& s) {
  static const std::regex safe(R"(^[A-Za-z0-9_@%+=:,./-]+$)");
  if (std::regex_match(s, safe)) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace {

// One argument with its {task} / {tasks} placeholders filled in by the shell.
std::string taskWord(const std::string& arg, int tasks) {
  std::string word, literal;
  auto flush = [&] {
    if (!literal.empty()) word += shellQuote(literal);
    literal.clear();
  };
  for (std::size_t i = 0; i < arg.size();) {
    if (arg.compare(i, 7, "{tasks}") == 0) {
      literal += std::to_string(tasks);
      i += 7;
    } else if (arg.compare(i, 6, "{task}") == 0) {
      flush();
      word += "\"$task\"";
      i += 6;
    } else {
      literal += arg[i++];
    }
  }
  flush();
  return word.empty() ? "''" : word;
}

}  // namespace

void validate(const ArrayJob& job) {
  checkPath(job.dir, "job folder");
  if (!job.workdir.empty()) checkPath(job.workdir, "--chdir");
  if (job.command.empty() || job.command.front().empty()) bad("command line", "command", "no command for the tasks");
  if (job.tasks < 1 || job.tasks > kMaxTaskId)
    bad("command line", "--tasks", std::to_string(job.tasks) + " tasks: need at least 1");
  if (job.maxRunning < 0) bad("command line", "--max-running", "must be >= 0 (0: no cap)");
  if (job.cpusPerTask < 0) bad("command line", "--cpus-per-task", "must be >= 0 (0: Slurm's default)");
  static const std::regex name(R"(^[A-Za-z0-9_.+-]{1,64}$)"), partition(R"(^[A-Za-z0-9_.,-]{1,256}$)"),
      memory(R"(^[0-9]{1,9}[KMGT]?$)");
  if (!std::regex_match(job.name, name))
    bad("command line", "--job-name", "'" + job.name + "': use letters, digits and _.+- (at most 64)");
  if (!job.partition.empty() && !std::regex_match(job.partition, partition))
    bad("command line", "--partition", "'" + job.partition + "' is not a partition name (or comma-separated list)");
  if (!job.time.empty()) parseTimeLimit(job.time, "command line", "--time");
  if (!job.memory.empty() && !std::regex_match(job.memory, memory))
    bad("command line", "--mem", "'" + job.memory + "' is not a size like 4000, 500M or 4G");
  for (const std::string& o : job.extraOptions) {
    if (o.size() < 2 || o[0] != '-')
      bad("command line", "sbatch option", "'" + o + "' is not an option (like --account=lab)");
    for (char c : o)
      if (std::isspace(static_cast<unsigned char>(c)))
        bad("command line", "sbatch option", "'" + o + "' holds whitespace, which an #SBATCH line cannot carry");
  }
}

std::string scriptText(const ArrayJob& job) {
  validate(job);
  const std::string dir = job.dir.string();
  const std::string cap = job.maxRunning > 0 ? "%" + std::to_string(job.maxRunning) : "";
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# A tangle job array (bench/slurm.cpp, docs/cluster.md): " << job.tasks << " task(s)"
    << (job.maxRunning > 0 ? ", at most " + std::to_string(job.maxRunning) + " at once" : "") << ".\n"
    << "# Each task runs the command below with its array task id and records its exit status in\n"
    << "# " << dir << "/status/task-ID.exit. To run chosen tasks again:\n"
    << "#   sbatch --array=3,5" << cap << " " << scriptPath(job.dir).string() << "\n"
    << "#SBATCH --job-name=" << job.name << "\n"
    << "#SBATCH --array=1-" << job.tasks << cap << "\n"
    << "#SBATCH --output=" << dir << "/logs/task-%a.job-%A.out\n"
    << "#SBATCH --error=" << dir << "/logs/task-%a.job-%A.err\n"
    << "#SBATCH --chdir=" << (job.workdir.empty() ? dir : job.workdir.string()) << "\n";
  if (!job.partition.empty()) s << "#SBATCH --partition=" << job.partition << "\n";
  if (!job.time.empty()) s << "#SBATCH --time=" << job.time << "\n";
  if (job.cpusPerTask > 0) s << "#SBATCH --cpus-per-task=" << job.cpusPerTask << "\n";
  if (!job.memory.empty()) s << "#SBATCH --mem=" << job.memory << "\n";
  for (const std::string& o : job.extraOptions) s << "#SBATCH " << o << "\n";
  s << "set -u\n"
    << "task=${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit this script with sbatch}\n"
    << "job=${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:-none}}\n"
    << "status_dir=" << shellQuote(dir + "/status") << "\n"
    << "host=$(hostname)\n"
    << "start=$(date +%s.%N)\n"
    << "# record EXIT SIGNAL SUFFIX: one status line, written whole (rename) so a reader never sees half.\n"
    << "record() {\n"
    << "  printf 'job=%s task=%s exit=%s signal=%s host=%s start=%s end=%s\\n' \\\n"
    << "    \"$job\" \"$task\" \"$1\" \"$2\" \"$host\" \"$start\" \"$(date +%s.%N)\" >\"$status_dir/.task-$task.$$\" &&\n"
    << "    mv -f \"$status_dir/.task-$task.$$\" \"$status_dir/task-$task.$3\"\n"
    << "}\n"
    << "mkdir -p \"$status_dir\"\n"
    << "record -1 none started\n"
    << "# Slurm sends SIGTERM at the time limit, on scancel and on preemption.\n"
    << "trap 'record 143 TERM exit; exit 143' TERM\n"
    << "echo \"tangle: array task $task of job $job on $host, $(date -u +%FT%TZ)\" >&2\n";
  for (std::size_t i = 0; i < job.command.size(); ++i) s << (i ? " " : "") << taskWord(job.command[i], job.tasks);
  s << "\n"
    << "rc=$?\n"
    << "record \"$rc\" none exit\n"
    << "exit \"$rc\"\n";
  return s.str();
}

fs::path writeScript(const ArrayJob& job) {
  const std::string text = scriptText(job);
  std::error_code ec;
  fs::create_directories(job.dir / "logs", ec);
  fs::create_directories(job.dir / "status", ec);
  if (ec) throw Error(job.dir.string() + ": cannot create the job folder: " + ec.message());
  const fs::path p = scriptPath(job.dir), tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw Error(tmp.string() + ": cannot write the job script");
  }
  fs::permissions(tmp, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);
  fs::rename(tmp, p);
  return p;
}

// ---------------------------------------------------------------------------------------------
// Commands

CommandResult run(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("run: empty command");
  int outPipe[2], errPipe[2];
  if (::pipe2(outPipe, O_CLOEXEC) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(errPipe, O_CLOEXEC) != 0) {
    ::close(outPipe[0]);
    ::close(outPipe[1]);
    throw Error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, outPipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, errPipe[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(outPipe[1]);
  ::close(errPipe[1]);
  if (rc != 0) {
    ::close(outPipe[0]);
    ::close(errPipe[0]);
    throw Error(argv[0] + ": cannot run: " + std::strerror(rc));
  }
  CommandResult r;
  pollfd fds[2] = {{outPipe[0], POLLIN, 0}, {errPipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string parseJobId(const std::string& sbatchOutput) {
  // The id is on the last non-empty line (sbatch may print warnings before it).
  std::string last;
  for (const std::string& l : split(sbatchOutput, '\n'))
    if (!trim(l).empty()) last = trim(l);
  const std::string id = last.substr(0, last.find(';'));
  if (id.empty() || id.size() > 18 || !std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw Error("sbatch --parsable printed no job id: '" + oneLine(sbatchOutput) + "'");
  return id;
}

std::string submit(const ArrayJob& job, const std::vector<int>& only, const std::string& sbatch) {
  validate(job);
  const std::vector<int> ids = normalized(only, job);
  const fs::path script = writeScript(job);
  for (int id : ids) {
    std::error_code ec;
    fs::remove(statusPath(job.dir, id), ec);
    fs::remove(startedPath(job.dir, id), ec);
  }
  std::vector<std::string> argv{sbatch, "--parsable"};
  const std::string list = formatTaskList(ids);
  if (!only.empty()) argv.push_back("--array=" + list + (job.maxRunning > 0 ? "%" + std::to_string(job.maxRunning) : ""));
  argv.push_back(script.string());
  const CommandResult r = run(argv);
  if (r.exitCode != 0)
    throw Error("sbatch " + script.string() + " failed (exit " + std::to_string(r.exitCode) +
                "): " + oneLine(r.err.empty() ? r.out : r.err));
  const std::string id = parseJobId(r.out);
  std::ofstream log(job.dir / "submissions.log", std::ios::app);
  log << isoNow() << " job " << id << " tasks " << list << (job.maxRunning > 0 ? "%" + std::to_string(job.maxRunning) : "")
      << "\n";
  return id;
}

std::string resubmitCommand(const ArrayJob& job, const std::vector<int>& tasks) {
  const std::string cap = job.maxRunning > 0 ? "%" + std::to_string(job.maxRunning) : "";
  return "sbatch --array=" + formatTaskList(normalized(tasks, job)) + cap + " " + shellQuote(scriptPath(job.dir).string());
}

std::vector<QueueEntry> parseQueue(const std::string& squeueOutput) {
  std::vector<QueueEntry> entries;
  for (const std::string& raw : split(squeueOutput, '\n')) {
    const std::string line = trim(raw);
    if (line.empty()) continue;
    const auto f = split(line, '|');
    if (f.size() < 3) throw Error("squeue printed an unexpected line: '" + line + "'");
    QueueEntry e;
    e.jobId = trim(f[0]);
    const auto task = parseCount(trim(f[1]), kMaxTaskId);
    e.task = task ? static_cast<int>(*task) : 0;
    e.state = trim(f[2]);
    for (std::size_t i = 3; i < f.size(); ++i) e.reason += (i > 3 ? "|" : "") + f[i];
    e.reason = trim(e.reason);
    entries.push_back(std::move(e));
  }
  return entries;
}

bool isFinalState(const std::string& state) {
  static const std::set<std::string> final{"COMPLETED",     "FAILED",    "CANCELLED", "TIMEOUT",  "NODE_FAIL",
                                           "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT",
                                           "REVOKED"};
  return final.count(state) > 0;
}

std::optional<StatusRecord> parseStatus(const std::string& text) {
  const std::string line = trim(text);
  if (line.empty() || line.find('\n') != std::string::npos) return std::nullopt;
  std::map<std::string, std::string> kv;
  std::istringstream in(line);
  for (std::string tok; in >> tok;) {
    const auto eq = tok.find('=');
    if (eq == std::string::npos) return std::nullopt;
    kv[tok.substr(0, eq)] = tok.substr(eq + 1);
  }
  for (const char* k : {"job", "task", "exit", "signal", "host", "start", "end"})
    if (!kv.count(k)) return std::nullopt;
  StatusRecord r;
  try {
    std::size_t used = 0;
    r.task = std::stoi(kv["task"], &used);
    if (used != kv["task"].size()) return std::nullopt;
    r.exitCode = std::stoi(kv["exit"], &used);
    if (used != kv["exit"].size()) return std::nullopt;
    r.start = std::stod(kv["start"]);
    r.end = std::stod(kv["end"]);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  r.jobId = kv["job"];
  r.host = kv["host"];
  r.signal = kv["signal"];
  return r;
}

// ---------------------------------------------------------------------------------------------
// Waiting

std::vector<int> ArrayReport::ids(TaskReport::State s) const {
  std::vector<int> v;
  for (const TaskReport& t : tasks)
    if (t.state == s) v.push_back(t.task);
  return v;
}

std::vector<int> ArrayReport::toResubmit() const {
  std::vector<int> v;
  for (const TaskReport& t : tasks)
    if (t.state != TaskReport::State::Succeeded) v.push_back(t.task);
  return v;
}

std::string ArrayReport::summary() const {
  const auto ok = ids(TaskReport::State::Succeeded);
  std::string s = std::to_string(ok.size()) + "/" + std::to_string(tasks.size()) + " tasks succeeded";
  for (auto [state, label] : {std::pair{TaskReport::State::Failed, "failed"}, {TaskReport::State::Missing, "missing"},
                              {TaskReport::State::Unfinished, "unfinished"}}) {
    std::string part;
    int shown = 0, count = 0;
    for (const TaskReport& t : tasks) {
      if (t.state != state) continue;
      ++count;
      if (++shown <= 8) part += (part.empty() ? "" : ", ") + std::to_string(t.task) + " (" + t.detail + ")";
    }
    if (count > 8) part += ", and " + std::to_string(count - 8) + " more";
    if (count) s += std::string("; ") + label + ": " + part;
  }
  if (timedOut) s += "; the wait timed out";
  return s;
}

ArrayReport collect(const ArrayJob& job, std::vector<int> tasks) {
  tasks = normalized(std::move(tasks), job);
  ArrayReport rep;
  for (int t : tasks) rep.tasks.push_back(reportOf(job.dir, t, readStatus(job.dir, t, ""), "", false));
  return rep;
}

ArrayReport wait(const ArrayJob& job, const std::string& jobId, std::vector<int> tasks, const WaitOptions& o) {
  using Clock = std::chrono::steady_clock;
  tasks = normalized(std::move(tasks), job);
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto sleepFor = [](double s) { std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, s))); };
  const std::set<int> wanted(tasks.begin(), tasks.end());
  std::map<int, std::string> lastState;
  std::map<int, StatusRecord> done;
  auto readAll = [&] {
    for (int t : tasks)
      if (!done.count(t))
        if (auto r = readStatus(job.dir, t, jobId)) done.emplace(t, *r);
  };

  ArrayReport rep;
  rep.jobId = jobId;
  double interval = std::max(0.05, o.pollMin);
  int failures = 0;
  bool over = false;
  while (true) {
    readAll();
    if (done.size() == tasks.size()) break;
    const CommandResult q = run({o.squeue, "--array", "--noheader", "--jobs=" + jobId, "--states=all",
                                 "--format=%F|%K|%T|%r"});
    if (q.exitCode == 0) {
      failures = 0;
      bool active = false;
      std::vector<QueueEntry> mine;
      for (QueueEntry& e : parseQueue(q.out)) {
        if (e.jobId != jobId) continue;
        if (wanted.count(e.task)) {
          lastState[e.task] = e.state;
          active = active || (!isFinalState(e.state) && !done.count(e.task));
        }
        mine.push_back(std::move(e));
      }
      // An array's tasks that were never split off its pending record show up without a task
      // id ("%K" of "1-4%2"): still to run.
      for (const QueueEntry& e : mine)
        if (e.task == 0 && !isFinalState(e.state)) active = true;
      if (o.progress) o.progress(mine, static_cast<int>(done.size()), static_cast<int>(tasks.size()));
      if (!active) over = true;
    } else if (q.err.find("Invalid job id") != std::string::npos) {
      over = true;  // the controller has forgotten the job (MinJobAge): it is over
    } else if (++failures > o.squeueRetries) {
      throw Error("squeue failed " + std::to_string(failures) + " times in a row (exit " + std::to_string(q.exitCode) +
                  "): " + oneLine(q.err));
    }
    if (over) {
      const auto settleEnd = elapsed() + o.settle;
      for (readAll(); done.size() < tasks.size() && elapsed() < settleEnd; readAll()) sleepFor(0.2);
      break;
    }
    if (o.timeout > 0 && elapsed() >= o.timeout) {
      rep.timedOut = true;
      break;
    }
    sleepFor(o.timeout > 0 ? std::min(interval, o.timeout - elapsed()) : interval);
    interval = std::min(interval * 1.5, std::max(o.pollMin, o.pollMax));
  }
  for (int t : tasks) {
    const auto it = done.find(t);
    const std::string state = lastState.count(t) ? lastState[t] : "";
    const bool unfinished = rep.timedOut && it == done.end() && !isFinalState(state);
    rep.tasks.push_back(reportOf(job.dir, t, it == done.end() ? std::nullopt : std::optional(it->second), state,
                                 unfinished));
  }
  return rep;
}

}  // namespace tangle::slurm
