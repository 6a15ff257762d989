// tangle-bench: the paper's Table I, measured. Every run is one child process
//   tangle solve scenarios/P.yaml --seed S+i --strategy X [--time-limit T] --out DIR/runs/P-X-SEED
// (OMPL seeds its RNG once per process, so a run's plan depends only on its own arguments and
// --jobs changes nothing but the timing). Its report.json gives the numbers; we add its wall and
// CPU time and, with --execute, the physics verdict of `tangle execute`.
//   tangle-bench [--problems takeout,flipreinsert,changehole,centerhook|all] [--runs N] [--seed S]
//                [--strategy lazy|eager|both] [--time-limit S] [--jobs J] [--execute] [--baselines]
//                --out DIR
// Writes DIR/results.json, DIR/results.csv, DIR/table.md, DIR/<problem>.log (OMPL benchmark log
// format, one experiment per file: ompl_benchmark_statistics parses it), DIR/times.png and
// DIR/times.svg (bench/plot_times.py). Prints the table on stdout; progress on stderr.
// Exit codes: 0 the benchmark ran (failed runs are results, shown in the table), 2 bad input,
// 3 internal error (e.g. the tangle binary is missing).
#include <fcntl.h>
#include <mujoco/mujoco.h>
#include <ompl/config.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "plan/report.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// Table I of the paper (five runs each, their hardware, MoveIt!; completion rate 100 %).
struct PaperRow {
  const char* key;
  double mean, stddev;
  int graspSwitches;
};
constexpr PaperRow kPaper[] = {{"takeout", 85.6, 16.2, 4},
                               {"flipreinsert", 91.2, 26.9, 7},
                               {"changehole", 65.8, 29.2, 3},
                               {"centerhook", 182, 275, 19}};
constexpr int kPaperRuns = 5;

const std::vector<std::string> kAllProblems{"takeout", "flipreinsert", "changehole", "centerhook"};
const std::vector<std::string> kPhases{"none",     "input",   "ring_planning", "first_grasp", "grasp_search",
                                       "handoff",  "retreat", "final_release", "time_limit",  "crashed"};

struct Options {
  std::vector<std::string> problems{"all"};
  int runs = 5;
  std::uint64_t seed = 1;
  std::string strategy = "lazy";
  double timeLimit = -1;
  int jobs = 1;
  bool execute = false, baselines = false;
  std::string out;
};

struct Run {
  std::string problem, problemName, strategy, scenario, dir, name;
  std::uint64_t seed = 1;
  double scenarioTimeLimit = 30;
  // tangle solve
  bool report = false, success = false;
  std::string failure, failedPhase;
  int exitCode = -1, signal = 0;
  double tTotal = 0, tRing = 0, tGrasp = 0, tArm = 0, tSimplify = 0, wall = 0, cpu = 0;
  int graspSwitches = 0, armCalls = 0, graspsEvaluated = 0, backtracks = 0;
  long long samples = 0;
  double motionSeconds = 0;
  // tangle execute
  bool executed = false, physicsPassed = false;
  int execExitCode = -1;
  double execWall = 0;
  std::vector<std::string> physicsReasons;
};

[[noreturn]] void badInput(const std::string& msg) { throw tangle::InputError("command line", "", msg); }

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Seconds with about three significant digits.
std::string secs(double v) {
  if (!std::isfinite(v)) return "-";
  const double a = std::abs(v);
  return fmt(a >= 100 ? "%.0f" : a >= 10 ? "%.1f" : a >= 1 ? "%.2f" : "%.3f", v);
}

std::string clock(double s) {
  const long t = std::lround(std::max(0.0, s));
  char b[32];
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm%02lds", t / 3600, t / 60 % 60, t % 60);
  else if (t >= 60) std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(b, sizeof b, "%lds", t);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Machine

struct Machine {
  std::string cpu = "unknown", hostname = "unknown", mujoco, ompl, commit = "unknown", date;
  std::string loadStart, loadEnd;  // /proc/loadavg: other work on the machine skews every time
  unsigned cores = 0;
  bool dirty = false;
  json toJson() const {
    return {{"cpu", cpu},       {"cores", cores},   {"hostname", hostname}, {"mujoco", mujoco},
            {"ompl", ompl},     {"git_commit", commit}, {"git_dirty", dirty}, {"date", date},
            {"loadavg_start", loadStart}, {"loadavg_end", loadEnd}};
  }
  std::string line() const {
    return "Machine: " + cpu + " (" + std::to_string(cores) + " logical cores), host " + hostname + "; MuJoCo " +
           mujoco + ", OMPL " + ompl + "; tangle " + commit + (dirty ? " (uncommitted changes)" : "") + "; " + date +
           "; load average (1/5/15 min) " + loadStart + " at the start, " + loadEnd + " at the end";
  }
};

std::string loadAverage() {
  std::istringstream in(readText("/proc/loadavg"));
  std::string a, b, c;
  in >> a >> b >> c;
  return a.empty() ? "unknown" : a + " " + b + " " + c;
}

Machine probeMachine() {
  Machine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  unsigned processors = 0;
  for (std::string l; std::getline(cpuinfo, l);) {
    const auto colon = l.find(':');
    if (colon == std::string::npos) continue;
    std::string key = l.substr(0, colon);
    while (!key.empty() && (key.back() == '\t' || key.back() == ' ')) key.pop_back();
    if (key == "processor") ++processors;
    if (key == "model name" && m.cpu == "unknown") {
      m.cpu = l.substr(colon + 1);
      m.cpu.erase(0, m.cpu.find_first_not_of(' '));
    }
  }
  m.cores = std::max(processors, std::thread::hardware_concurrency());
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) == 0 && host[0]) m.hostname = host;
  m.mujoco = mj_versionString();
  // Debian's ompl/config.h leaves OMPL_VERSION empty; the numeric macros are always set.
  m.ompl = OMPL_VERSION;
  if (m.ompl.empty())
    m.ompl = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
             std::to_string(OMPL_PATCH_VERSION);
  const std::string git = "git -C " + quoted(TANGLE_SOURCE_DIR);
  const std::string head = capture(git + " rev-parse HEAD 2>/dev/null");
  if (head.size() == 40) {
    m.commit = head;
    m.dirty = !capture(git + " status --porcelain --untracked-files=no 2>/dev/null").empty();
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  m.date = b;
  m.loadStart = loadAverage();
  return m;
}

// ---------------------------------------------------------------------------------------------
// Child processes

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, argv[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

struct Exit {
  int code = -1, signal = 0;
  double cpu = 0;
};

Exit decode(int status, const rusage& ru) {
  Exit e;
  if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  e.cpu = ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
  return e;
}

// Runs one command to completion (for probes and bench_ring), output to `log`.
Exit runToEnd(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = spawn(argv, log);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0)
    if (errno != EINTR) throw std::runtime_error("wait4 failed");
  return decode(status, ru);
}

void readReport(Run& r) {
  tangle::plan::SolveReport rep;
  try {
    rep = tangle::plan::readReport((fs::path(r.dir) / "report.json").string());
  } catch (const std::exception&) {
    r.report = false;
    r.success = false;
    r.failedPhase = "crashed";
    r.failure = r.signal ? "tangle solve killed by signal " + std::to_string(r.signal)
                         : "tangle solve exited " + std::to_string(r.exitCode) + " without a report.json";
    return;
  }
  r.report = true;
  r.success = rep.success && r.exitCode == 0 && fs::exists(fs::path(r.dir) / "plan.json");
  r.failure = rep.failure;
  r.failedPhase = tangle::plan::nameString(rep.failedPhase);
  if (!r.success && r.failedPhase.empty()) r.failedPhase = "crashed";
  if (!r.success && r.failure.empty()) r.failure = "tangle solve exited " + std::to_string(r.exitCode);
  r.tTotal = rep.time.total;
  r.tRing = rep.time.ringPlanning;
  r.tGrasp = rep.time.graspSearch;
  r.tArm = rep.time.armPlanning;
  r.tSimplify = rep.time.simplification;
  r.graspSwitches = rep.graspSwitches;
  r.armCalls = rep.armPlanningCalls;
  r.graspsEvaluated = rep.graspsEvaluated;
  r.backtracks = rep.backtracks;
  r.samples = rep.samples;
  r.motionSeconds = rep.motionSeconds;
}

void readExecution(Run& r) {
  r.executed = true;
  try {
    const json j = json::parse(readText(fs::path(r.dir) / "execution.json"));
    r.physicsPassed = j.value("passed", false);
    if (j.contains("reasons") && j["reasons"].is_array())
      for (const auto& why : j["reasons"])
        if (why.is_string()) r.physicsReasons.push_back(why.get<std::string>());
  } catch (const std::exception&) {
    r.physicsPassed = false;
    r.physicsReasons.push_back("tangle execute exited " + std::to_string(r.execExitCode) + " without an execution.json");
  }
}

// ---------------------------------------------------------------------------------------------
// Progress

class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(::isatty(2)), start_(Clock::now()) {}
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  void done(const Run& r) {
    ++done_;
    char line[512];
    std::snprintf(line, sizeof line, "[%d/%d] %s %s seed %llu: %s %s s%s%s", done_, total_, r.problem.c_str(),
                  r.strategy.c_str(), static_cast<unsigned long long>(r.seed),
                  r.success ? "ok" : ("FAILED (" + r.failedPhase + ")").c_str(), secs(r.tTotal).c_str(),
                  r.executed ? (r.physicsPassed ? ", physics passed" : ", physics FAILED") : "",
                  r.success ? "" : (": " + r.failure.substr(0, 200)).c_str());
    if (tty_) {
      if (!r.success || (r.executed && !r.physicsPassed)) std::fprintf(stderr, "\r\033[K%s\n", oneLine(line).c_str());
      draw();
    } else {
      std::fprintf(stderr, "%s\n", oneLine(line).c_str());
    }
  }

  void tick() {
    if (tty_ && std::chrono::duration<double>(Clock::now() - lastDraw_).count() > 0.25) draw();
  }

  void finish() {
    if (tty_) {
      draw();
      std::fputc('\n', stderr);
    }
  }

 private:
  void draw() {
    lastDraw_ = Clock::now();
    const double el = elapsed();
    const int width = 30;
    const int filled = total_ ? done_ * width / total_ : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    const std::string eta = done_ ? clock(el / done_ * (total_ - done_)) : "?";
    std::fprintf(stderr, "\r\033[K[%s] %d/%d runs  elapsed %s  ETA %s", bar.c_str(), done_, total_, clock(el).c_str(),
                 eta.c_str());
    std::fflush(stderr);
  }
  int total_, done_ = 0;
  bool tty_;
  Clock::time_point start_, lastDraw_{};
};

// Runs every solve (and execute) with at most `jobs` children at a time.
void runAll(std::vector<Run>& runs, const Options& o, const std::string& tangle, bool canExecute, Progress& progress) {
  struct Active {
    std::size_t run;
    bool executing;
    Clock::time_point start;
  };
  std::map<pid_t, Active> active;
  std::size_t next = 0, finished = 0;
  auto startSolve = [&](std::size_t i) {
    Run& r = runs[i];
    fs::remove_all(r.dir);  // nothing stale may pass for this run's output
    fs::create_directories(r.dir);
    std::vector<std::string> argv{tangle,        "solve",      r.scenario, "--seed", std::to_string(r.seed),
                                  "--strategy", r.strategy, "--out",     r.dir};
    if (o.timeLimit > 0) {
      argv.push_back("--time-limit");
      argv.push_back(fmt("%.17g", o.timeLimit));
    }
    active[spawn(argv, r.dir + "/solve.log")] = {i, false, Clock::now()};
  };
  while (finished < runs.size()) {
    while (active.size() < static_cast<std::size_t>(o.jobs) && next < runs.size()) startSolve(next++);
    int status = 0;
    rusage ru{};
    const pid_t pid = ::wait4(-1, &status, WNOHANG, &ru);
    if (pid < 0 && errno != EINTR) throw std::runtime_error(std::string("wait4 failed: ") + std::strerror(errno));
    if (pid <= 0) {
      progress.tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    const auto it = active.find(pid);
    if (it == active.end()) continue;
    const Active a = it->second;
    active.erase(it);
    Run& r = runs[a.run];
    const Exit e = decode(status, ru);
    const double wall = std::chrono::duration<double>(Clock::now() - a.start).count();
    if (!a.executing) {
      r.exitCode = e.code;
      r.signal = e.signal;
      r.wall = wall;
      r.cpu = e.cpu;
      readReport(r);
      if (o.execute && canExecute && r.success) {
        active[spawn({tangle, "execute", r.dir}, r.dir + "/execute.log")] = {a.run, true, Clock::now()};
        continue;
      }
    } else {
      r.execExitCode = e.signal ? -e.signal : e.code;
      r.execWall = wall;
      readExecution(r);
    }
    ++finished;
    progress.done(r);
  }
}

// ---------------------------------------------------------------------------------------------
// Statistics and outputs

struct Stats {
  int n = 0;
  double mean = NAN, stddev = NAN, median = NAN, p95 = NAN;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : NAN;  // undefined for one run
  s.median = quantile(v, 0.5);
  s.p95 = quantile(v, 0.95);
  return s;
}

template <class F>
double meanOf(const std::vector<const Run*>& rs, F f) {
  if (rs.empty()) return NAN;
  double s = 0;
  for (const Run* r : rs) s += f(*r);
  return s / static_cast<double>(rs.size());
}

std::vector<std::string> strategiesOf(const Options& o) {
  if (o.strategy == "both") return {"lazy", "eager"};
  return {o.strategy};
}

struct Group {
  std::string problem, problemName, strategy;
  std::vector<const Run*> all, ok;
};

std::vector<Group> groups(const std::vector<Run>& runs, const Options& o) {
  std::vector<Group> gs;
  for (const auto& p : o.problems)
    for (const auto& s : strategiesOf(o)) {
      Group g;
      g.problem = p;
      g.strategy = s;
      for (const Run& r : runs)
        if (r.problem == p && r.strategy == s) {
          g.problemName = r.problemName;
          g.all.push_back(&r);
          if (r.success) g.ok.push_back(&r);
        }
      gs.push_back(std::move(g));
    }
  return gs;
}

json groupSummary(const Group& g, bool execute) {
  std::vector<double> t;
  for (const Run* r : g.ok) t.push_back(r->tTotal);
  const Stats s = stats(t);
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j = {{"problem", g.problem},
            {"strategy", g.strategy},
            {"runs", g.all.size()},
            {"successes", g.ok.size()},
            {"success_rate", g.all.empty() ? 0.0 : static_cast<double>(g.ok.size()) / static_cast<double>(g.all.size())},
            {"time_total", {{"mean", num(s.mean)}, {"std", num(s.stddev)}, {"median", num(s.median)}, {"p95", num(s.p95)}}},
            {"time_mean",
             {{"ring_planning", num(meanOf(g.ok, [](const Run& r) { return r.tRing; }))},
              {"grasp_search", num(meanOf(g.ok, [](const Run& r) { return r.tGrasp; }))},
              {"arm_planning", num(meanOf(g.ok, [](const Run& r) { return r.tArm; }))},
              {"simplification", num(meanOf(g.ok, [](const Run& r) { return r.tSimplify; }))}}},
            {"wall_time_mean", num(meanOf(g.all, [](const Run& r) { return r.wall; }))},
            {"grasp_switches_mean", num(meanOf(g.ok, [](const Run& r) { return r.graspSwitches; }))},
            {"arm_planning_calls_mean", num(meanOf(g.ok, [](const Run& r) { return r.armCalls; }))}};
  if (execute) {
    int passed = 0;
    for (const Run* r : g.all) passed += r->executed && r->physicsPassed;
    j["physics_passed"] = passed;
  }
  return j;
}

std::string markdownTable(const std::vector<Run>& runs, const Options& o, bool executed, const Machine& m) {
  std::ostringstream t;
  t << "| problem | strategy | runs | solved | mean (s) | std (s) | median (s) | p95 (s) | ring (s) | grasp search (s) "
       "| arm planning (s) | simplification (s) | grasp switches | arm-planning calls |";
  if (executed) t << " physics passed |";
  t << " paper (their hardware, MoveIt!): solved | paper (their hardware, MoveIt!): mean (s) "
       "| paper (their hardware, MoveIt!): std (s) | paper (their hardware, MoveIt!): grasp switches |\n|";
  const int cols = 14 + (executed ? 1 : 0) + 4;
  for (int i = 0; i < cols; ++i) t << (i < 2 ? "---|" : "--:|");
  t << "\n";
  std::string lastProblem;
  for (const Group& g : groups(runs, o)) {
    std::vector<double> times;
    for (const Run* r : g.ok) times.push_back(r->tTotal);
    const Stats s = stats(times);
    const bool first = g.problem != lastProblem;
    lastProblem = g.problem;
    char solved[64];
    std::snprintf(solved, sizeof solved, "%zu/%zu (%.0f %%)", g.ok.size(), g.all.size(),
                  g.all.empty() ? 0.0 : 100.0 * static_cast<double>(g.ok.size()) / static_cast<double>(g.all.size()));
    t << "| " << (first ? g.problemName : "") << " | " << g.strategy << " | " << g.all.size() << " | " << solved
      << " | " << secs(s.mean) << " | " << secs(s.stddev) << " | " << secs(s.median) << " | " << secs(s.p95) << " | "
      << secs(meanOf(g.ok, [](const Run& r) { return r.tRing; })) << " | "
      << secs(meanOf(g.ok, [](const Run& r) { return r.tGrasp; })) << " | "
      << secs(meanOf(g.ok, [](const Run& r) { return r.tArm; })) << " | "
      << secs(meanOf(g.ok, [](const Run& r) { return r.tSimplify; })) << " | "
      << (g.ok.empty() ? "-" : fmt("%.1f", meanOf(g.ok, [](const Run& r) { return r.graspSwitches; }))) << " | "
      << (g.ok.empty() ? "-" : fmt("%.1f", meanOf(g.ok, [](const Run& r) { return r.armCalls; }))) << " |";
    if (executed) {
      int passed = 0, tried = 0;
      for (const Run* r : g.all) {
        tried += r->executed;
        passed += r->executed && r->physicsPassed;
      }
      t << " " << passed << "/" << g.all.size() << (tried < static_cast<int>(g.all.size()) ? " (" + std::to_string(tried) + " executed)" : "")
        << " |";
    }
    const PaperRow* p = nullptr;
    for (const auto& row : kPaper)
      if (g.problem == row.key) p = &row;
    if (first && p)
      t << " " << kPaperRuns << "/" << kPaperRuns << " (100 %) | " << secs(p->mean) << " | " << secs(p->stddev) << " | "
        << p->graspSwitches << " |\n";
    else
      t << "  |  |  |  |\n";
  }
  t << "\nTimes are `tangle solve`'s own total plan time (report.json `time.total`) over the solved runs, phases are "
       "means over the solved runs; seeds "
    << o.seed << ".." << o.seed + static_cast<std::uint64_t>(o.runs) - 1 << ", " << o.jobs
    << " run(s) at a time. The paper's numbers are its Table I (five runs each on its own hardware, with MoveIt!).\n";
  std::vector<const Run*> failed;
  for (const Run& r : runs)
    if (!r.success) failed.push_back(&r);
  if (!failed.empty()) {
    t << "\nFailed runs:\n";
    for (const Run* r : failed)
      t << "- " << r->problemName << " " << r->strategy << " seed " << r->seed << ": " << r->failedPhase << ": "
        << oneLine(r->failure) << " (" << secs(r->tTotal) << " s)\n";
  }
  // Is the time limit honoured? The slowest run of all against its limit (report.json time).
  const Run* slowest = nullptr;
  double worst = -1;
  for (const Run& r : runs) {
    const double limit = o.timeLimit > 0 ? o.timeLimit : r.scenarioTimeLimit;
    if (r.report && r.tTotal / limit > worst) {
      worst = r.tTotal / limit;
      slowest = &r;
    }
  }
  if (slowest)
    t << "\nTime limit: the slowest run (" << slowest->problemName << " " << slowest->strategy << " seed "
      << slowest->seed << ", " << (slowest->success ? "solved" : "failed") << ") returned after "
      << secs(slowest->tTotal) << " s, " << fmt("%.1f", 100.0 * worst) << " % of its limit of "
      << secs(o.timeLimit > 0 ? o.timeLimit : slowest->scenarioTimeLimit) << " s.\n";
  if (executed) {
    bool any = false;
    for (const Run& r : runs)
      if (r.executed && !r.physicsPassed) {
        if (!any) t << "\nPhysics failures (`tangle execute`):\n";
        any = true;
        t << "- " << r.problemName << " " << r.strategy << " seed " << r.seed << ": "
          << (r.physicsReasons.empty() ? std::string("failed") : oneLine(r.physicsReasons.front())) << "\n";
      }
  }
  t << "\n" << m.line() << "\n";
  return t.str();
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' || c == '\r' ? ' ' : c);
  return q + "\"";
}

void writeFile(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + p.string());
    f << text;
    if (!f) throw std::runtime_error("write failed: " + p.string());
  }
  fs::rename(tmp, p);
}

std::string csv(const std::vector<Run>& runs, bool execute) {
  std::ostringstream c;
  c << "problem,strategy,seed,success,failed_phase,failure,exit_code,time_total,time_ring_planning,time_grasp_search,"
       "time_arm_planning,time_simplification,wall_time,cpu_time,grasp_switches,arm_planning_calls,grasps_evaluated,"
       "backtracks,samples,motion_seconds,physics_passed,run_dir\n";
  for (const Run& r : runs) {
    c << r.problem << "," << r.strategy << "," << r.seed << "," << (r.success ? 1 : 0) << "," << r.failedPhase << ","
      << csvField(oneLine(r.failure)) << "," << (r.signal ? -r.signal : r.exitCode) << "," << fmt("%.9g", r.tTotal)
      << "," << fmt("%.9g", r.tRing) << "," << fmt("%.9g", r.tGrasp) << "," << fmt("%.9g", r.tArm) << ","
      << fmt("%.9g", r.tSimplify) << "," << fmt("%.6f", r.wall) << "," << fmt("%.6f", r.cpu) << "," << r.graspSwitches
      << "," << r.armCalls << "," << r.graspsEvaluated << "," << r.backtracks << "," << r.samples << ","
      << fmt("%.9g", r.motionSeconds) << "," << (execute && r.executed ? (r.physicsPassed ? "1" : "0") : "") << ","
      << csvField(r.dir) << "\n";
  }
  return c.str();
}

json runJson(const Run& r, const std::string& outDir) {
  json j = {{"problem", r.problem},
            {"problem_name", r.problemName},
            {"strategy", r.strategy},
            {"seed", r.seed},
            {"run_dir", fs::relative(r.dir, outDir).string()},
            {"success", r.success},
            {"failure", r.failure},
            {"failed_phase", r.failedPhase},
            {"report_found", r.report},
            {"exit_code", r.exitCode},
            {"time",
             {{"total", r.tTotal},
              {"ring_planning", r.tRing},
              {"grasp_search", r.tGrasp},
              {"arm_planning", r.tArm},
              {"simplification", r.tSimplify}}},
            {"wall_time", r.wall},
            {"cpu_time", r.cpu},
            {"grasp_switches", r.graspSwitches},
            {"arm_planning_calls", r.armCalls},
            {"grasps_evaluated", r.graspsEvaluated},
            {"backtracks", r.backtracks},
            {"samples", r.samples},
            {"motion_seconds", r.motionSeconds},
            {"physics", nullptr}};
  if (r.signal) j["signal"] = r.signal;
  if (r.executed)
    j["physics"] = {{"passed", r.physicsPassed}, {"exit_code", r.execExitCode}, {"wall_time", r.execWall},
                    {"reasons", r.physicsReasons}};
  return j;
}

// One OMPL benchmark log per problem (the format holds one experiment per file), planners
// tangle-lazy / tangle-eager; ompl_benchmark_statistics turns it into an SQLite database.
std::string omplLog(const std::vector<Run>& runs, const Options& o, const std::string& problem, bool execute,
                    const Machine& m, double seconds, const std::string& commandLine) {
  std::vector<const Run*> mine;
  for (const Run& r : runs)
    if (r.problem == problem) mine.push_back(&r);
  if (mine.empty()) return "";
  const Run& any = *mine.front();
  std::ostringstream l;
  l << "OMPL version " << m.ompl << "\n";
  l << "Experiment " << any.problemName << "\n";
  l << "4 experiment properties\n";
  l << "scenario TEXT = " << any.scenario << "\n";
  l << "tangle_commit TEXT = " << m.commit << (m.dirty ? "+dirty" : "") << "\n";
  l << "mujoco_version TEXT = " << m.mujoco << "\n";
  l << "jobs INTEGER = " << o.jobs << "\n";
  l << "Running on " << m.hostname << "\n";
  l << "Starting at " << m.date << "\n";
  l << "<<<|\n" << commandLine << "\n|>>>\n";
  l << "<<<|\n" << m.cpu << " (" << m.cores << " logical cores)\n|>>>\n";
  l << o.seed << " is the random seed\n";
  l << fmt("%.17g", o.timeLimit > 0 ? o.timeLimit : any.scenarioTimeLimit) << " seconds per run\n";
  l << "0 MB per run\n";
  l << o.runs << " runs per planner\n";
  l << fmt("%.6f", seconds) << " seconds spent to collect the data\n";
  l << "1 enum types\nfailed_phase";
  for (const auto& p : kPhases) l << "|" << p;
  l << "\n";
  const auto strategies = strategiesOf(o);
  l << strategies.size() << " planners\n";
  for (const auto& s : strategies) {
    l << "tangle-" << s << "\n";
    l << "1 common properties\nstrategy = " << s << "\n";
    std::vector<std::pair<std::string, std::string>> props{
        {"time", "REAL"},           {"solved", "BOOLEAN"},           {"failed_phase", "ENUM"},
        {"seed", "INTEGER"},        {"wall_time", "REAL"},           {"cpu_time", "REAL"},
        {"ring_planning_time", "REAL"}, {"grasp_search_time", "REAL"}, {"arm_planning_time", "REAL"},
        // not "simplification_time": the script would add it to "time" (ours already includes it)
        {"simplify_time", "REAL"},  {"grasp_switches", "INTEGER"},   {"arm_planning_calls", "INTEGER"},
        {"grasps_evaluated", "INTEGER"}, {"backtracks", "INTEGER"},  {"samples", "INTEGER"},
        {"motion_seconds", "REAL"}};
    if (execute) props.push_back({"physics_passed", "BOOLEAN"});
    l << props.size() << " properties for each run\n";
    for (const auto& [name, type] : props) l << name << " " << type << "\n";
    std::vector<const Run*> rs;
    for (const Run* r : mine)
      if (r->strategy == s) rs.push_back(r);
    l << rs.size() << " runs\n";
    for (const Run* r : rs) {
      const auto phase = std::find(kPhases.begin(), kPhases.end(), r->success ? "none" : r->failedPhase);
      const long phaseIndex = phase == kPhases.end() ? static_cast<long>(kPhases.size()) - 1 : phase - kPhases.begin();
      const bool have = r->report;  // counts are unknown when the child left no report
      l << fmt("%.9g", r->tTotal) << "; " << (r->success ? 1 : 0) << "; " << phaseIndex << "; " << r->seed << "; "
        << fmt("%.6f", r->wall) << "; " << fmt("%.6f", r->cpu) << "; " << (have ? fmt("%.9g", r->tRing) : "") << "; "
        << (have ? fmt("%.9g", r->tGrasp) : "") << "; " << (have ? fmt("%.9g", r->tArm) : "") << "; "
        << (have ? fmt("%.9g", r->tSimplify) : "") << "; " << (have ? std::to_string(r->graspSwitches) : "") << "; "
        << (have ? std::to_string(r->armCalls) : "") << "; " << (have ? std::to_string(r->graspsEvaluated) : "")
        << "; " << (have ? std::to_string(r->backtracks) : "") << "; " << (have ? std::to_string(r->samples) : "")
        << "; " << (have ? fmt("%.9g", r->motionSeconds) : "") << "; ";
      if (execute) l << (r->executed ? (r->physicsPassed ? "1" : "0") : "") << "; ";
      l << "\n";
    }
    l << ".\n";
  }
  return l.str();
}

Options parse(int argc, char** argv) {
  Options o;
  CLI::App app{"tangle-bench: the paper's Table I, measured (one `tangle solve` process per run)"};
  app.add_option("--problems", o.problems, "comma-separated: takeout,flipreinsert,changehole,centerhook or all")
      ->delimiter(',');
  app.add_option("--runs", o.runs, "runs (seeds) per problem and strategy");
  app.add_option("--seed", o.seed, "first seed (runs use seed, seed+1, ...)");
  app.add_option("--strategy", o.strategy, "lazy, eager or both");
  app.add_option("--time-limit", o.timeLimit, "seconds per solve (default: each scenario's)");
  app.add_option("--jobs", o.jobs, "solves run at a time (changes only the timing)");
  app.add_flag("--execute", o.execute, "also run `tangle execute` on every plan (physics verdict)");
  app.add_flag("--baselines", o.baselines, "also run bench_ring (level 1 against OMPL planners from scratch)");
  app.add_option("--out", o.out, "output folder")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    std::exit(0);
  }
  std::vector<std::string> problems;
  for (const auto& p : o.problems) {
    if (p == "all") {
      for (const auto& a : kAllProblems)
        if (std::find(problems.begin(), problems.end(), a) == problems.end()) problems.push_back(a);
      continue;
    }
    if (std::find(kAllProblems.begin(), kAllProblems.end(), p) == kAllProblems.end())
      badInput("--problems: unknown problem '" + p + "' (expected takeout, flipreinsert, changehole, centerhook or all)");
    if (std::find(problems.begin(), problems.end(), p) == problems.end()) problems.push_back(p);
  }
  if (problems.empty()) badInput("--problems: no problem given");
  o.problems = problems;
  if (o.runs < 1) badInput("--runs: must be at least 1, not " + std::to_string(o.runs));
  if (o.jobs < 1) badInput("--jobs: must be at least 1, not " + std::to_string(o.jobs));
  if (o.seed < 1 || o.seed > (~0ull >> 2)) badInput("--seed: must be a positive integer");
  if (app.count("--time-limit") && !(o.timeLimit > 0 && std::isfinite(o.timeLimit)))
    badInput("--time-limit: must be a positive number of seconds, not " + fmt("%g", o.timeLimit));
  if (o.strategy != "lazy" && o.strategy != "eager" && o.strategy != "both")
    badInput("--strategy: must be lazy, eager or both, not '" + o.strategy + "'");
  return o;
}

int bench(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string tangle = (self.parent_path() / "tangle").string();
  if (::access(tangle.c_str(), X_OK) != 0) throw std::runtime_error("no tangle binary next to tangle-bench: " + tangle);
  fs::create_directories(fs::path(o.out) / "runs");
  const std::string out = fs::absolute(o.out).lexically_normal().string();

  std::string commandLine;
  json command = json::array();
  for (int i = 0; i < argc; ++i) {
    commandLine += (i ? " " : "") + std::string(argv[i]);
    command.push_back(argv[i]);
  }
  Machine m = probeMachine();

  bool canExecute = false;
  if (o.execute) {
    const Exit e = runToEnd({tangle, "execute", "--help"}, out + "/execute-probe.log");
    canExecute = e.code == 0;
    if (!canExecute)
      std::fprintf(stderr, "tangle-bench: `tangle execute` is not available in %s (%s); physics verdicts skipped\n",
                   tangle.c_str(), oneLine(readText(out + "/execute-probe.log")).substr(0, 200).c_str());
    fs::remove(out + "/execute-probe.log");
  }

  std::vector<Run> runs;
  for (const auto& p : o.problems) {
    const std::string scenario = tangle::sim::sourcePath("scenarios/" + p + ".yaml");
    const tangle::planner::Scenario s = tangle::planner::loadScenario(scenario);
    for (const auto& strategy : strategiesOf(o))
      for (int i = 0; i < o.runs; ++i) {
        Run r;
        r.problem = p;
        r.problemName = tangle::planner::problemName(s.problem);
        r.strategy = strategy;
        r.scenario = scenario;
        r.scenarioTimeLimit = s.timeLimit;
        r.seed = o.seed + static_cast<std::uint64_t>(i);
        r.name = p + "-" + strategy + "-" + std::to_string(r.seed);
        r.dir = out + "/runs/" + r.name;
        runs.push_back(std::move(r));
      }
  }

  std::fprintf(stderr, "tangle-bench: %zu runs (%zu problem(s) x %zu strateg%s x %d seeds from %llu), %d at a time -> %s\n",
               runs.size(), o.problems.size(), strategiesOf(o).size(), strategiesOf(o).size() == 1 ? "y" : "ies",
               o.runs, static_cast<unsigned long long>(o.seed), o.jobs, out.c_str());
  Progress progress(static_cast<int>(runs.size()));
  runAll(runs, o, tangle, canExecute, progress);
  progress.finish();
  const double benchSeconds = progress.elapsed();
  const bool executed = o.execute && canExecute;
  m.loadEnd = loadAverage();

  // Baselines: bench_ring over the same problems and seeds.
  std::string baselineTable;
  json baselines = nullptr;
  if (o.baselines) {
    const std::string benchRing = (self.parent_path() / "bench_ring").string();
    if (::access(benchRing.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "tangle-bench: no bench_ring next to tangle-bench (%s); baselines skipped\n", benchRing.c_str());
    } else {
      std::string list;
      for (const auto& p : o.problems) list += (list.empty() ? "" : ",") + p;
      std::vector<std::string> argvRing{benchRing, "--problems", list, "--runs", std::to_string(o.runs), "--seed",
                                        std::to_string(o.seed), "--out", out + "/baselines.md"};
      if (o.timeLimit > 0) {
        argvRing.push_back("--time-limit");
        argvRing.push_back(fmt("%.17g", o.timeLimit));
      }
      std::string cmd;
      for (const auto& a : argvRing) cmd += (cmd.empty() ? "" : " ") + a;
      std::fprintf(stderr, "tangle-bench: baselines: %s (log: %s/baselines.log)\n", cmd.c_str(), out.c_str());
      const auto t0 = Clock::now();
      const Exit e = runToEnd(argvRing, out + "/baselines.log");
      const double secsRing = std::chrono::duration<double>(Clock::now() - t0).count();
      baselineTable = e.code == 0 ? readText(out + "/baselines.md") : "";
      if (e.code != 0)
        std::fprintf(stderr, "tangle-bench: bench_ring failed (exit %d); see %s/baselines.log\n", e.code, out.c_str());
      baselines = {{"command", argvRing}, {"exit_code", e.code}, {"wall_time", secsRing}, {"table", baselineTable}};
    }
  }

  std::string table = markdownTable(runs, o, executed, m);
  if (!baselineTable.empty())
    table += "\nLevel 1 alone (`bench_ring`): the shipped roadmap against OMPL planners from scratch\n\n" + baselineTable;

  json results = {{"format", "tangle-bench"}, {"version", 1}, {"command", command}, {"command_line", commandLine},
                  {"machine", m.toJson()},
                  {"options",
                   {{"problems", o.problems},
                    {"runs", o.runs},
                    {"seed", o.seed},
                    {"strategy", o.strategy},
                    {"time_limit", o.timeLimit > 0 ? json(o.timeLimit) : json(nullptr)},
                    {"jobs", o.jobs},
                    {"execute", o.execute},
                    {"execute_available", canExecute},
                    {"baselines", o.baselines}}},
                  {"bench_seconds", benchSeconds}};
  json summary = json::array();
  for (const Group& g : groups(runs, o)) summary.push_back(groupSummary(g, executed));
  results["summary"] = summary;
  json paper = json::array();
  for (const auto& p : kPaper)
    paper.push_back({{"problem", p.key}, {"runs", kPaperRuns}, {"success_rate", 1.0}, {"time_mean", p.mean},
                     {"time_std", p.stddev}, {"grasp_switches_mean", p.graspSwitches}});
  results["paper"] = {{"source", "Table I, their hardware, MoveIt!"}, {"rows", paper}};
  json jr = json::array();
  for (const Run& r : runs) jr.push_back(runJson(r, out));
  results["runs"] = jr;
  results["baselines"] = baselines;

  writeFile(fs::path(out) / "results.json", results.dump(1) + "\n");
  writeFile(fs::path(out) / "results.csv", csv(runs, executed));
  writeFile(fs::path(out) / "table.md", table);
  for (const auto& p : o.problems)
    writeFile(fs::path(out) / (p + ".log"), omplLog(runs, o, p, executed, m, benchSeconds, commandLine));

  // Box plots (bench/plot_times.py, matplotlib). A missing tool is reported, not fatal.
  const std::string script = tangle::sim::sourcePath("bench/plot_times.py");
  // Debian's interpreter first: python3-matplotlib is installed for it, not for a python3 that
  // may come earlier on PATH (pyenv, venv).
  const std::vector<std::string> python = ::access("/usr/bin/python3", X_OK) == 0
                                              ? std::vector<std::string>{"/usr/bin/python3"}
                                              : std::vector<std::string>{"/usr/bin/env", "python3"};
  std::vector<std::string> plot = python;
  plot.insert(plot.end(), {script, out + "/results.csv", out + "/times"});
  const Exit e = runToEnd(plot, out + "/plot.log");
  if (e.code != 0)
    std::fprintf(stderr, "tangle-bench: no plots (%s exited %d): %s\n", script.c_str(), e.code,
                 oneLine(readText(out + "/plot.log")).substr(0, 300).c_str());

  std::fputs(table.c_str(), stdout);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return bench(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tangle-bench: command line: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const tangle::InputError& e) {
    std::fprintf(stderr, "tangle-bench: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tangle-bench: internal error: %s\n", oneLine(e.what()).c_str());
    return 3;
  }
}
