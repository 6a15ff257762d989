#include "bench/runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>

#include "bench/campaign.hpp"
#include "bench/text.hpp"
#include "plan/report.hpp"

extern char** environ;

namespace tangle::bench {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

namespace {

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

Exit decode(int status, const rusage& ru) {
  Exit e;
  if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  e.cpu = ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
  return e;
}

}  // namespace

Exit runToEnd(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = spawn(argv, log);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0)
    if (errno != EINTR) throw std::runtime_error("wait4 failed");
  return decode(status, ru);
}

namespace {

void readReport(RunResult& r) {
  plan::SolveReport rep;
  try {
    rep = plan::readReport((fs::path(r.dir) / "report.json").string());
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
  r.failedPhase = plan::nameString(rep.failedPhase);
  if (!r.success && r.failedPhase.empty()) r.failedPhase = "crashed";
  if (!r.success && r.failure.empty()) r.failure = "tangle solve exited " + std::to_string(r.exitCode);
  r.solve = rep;
}

// DIR/execution.json of grasp mode `mode` (kept as DIR/execution-MODE.json when there are
// several); the first mode's is also the run's physics verdict.
void readExecution(RunResult& r, const std::string& mode, int exitCode, double wall, bool several) {
  RunResult::ModePhysics m;
  m.mode = mode;
  m.exitCode = exitCode;
  m.wall = wall;
  const fs::path file = fs::path(r.dir) / "execution.json";
  try {
    const json j = json::parse(readText(file));
    m.passed = j.value("passed", false);
    if (j.contains("reasons") && j["reasons"].is_array())
      for (const auto& why : j["reasons"])
        if (why.is_string()) m.reasons.push_back(why.get<std::string>());
  } catch (const std::exception&) {
    m.passed = false;
    m.reasons.push_back("tangle execute exited " + std::to_string(exitCode) + " without an execution.json");
  }
  std::error_code ec;
  if (several) fs::copy_file(file, fs::path(r.dir) / ("execution-" + mode + ".json"), fs::copy_options::overwrite_existing, ec);
  if (r.modes.empty()) {
    r.executed = true;
    r.physicsPassed = m.passed;
    r.execExitCode = exitCode;
    r.execWall = wall;
    r.physicsReasons = m.reasons;
  }
  r.modes.push_back(std::move(m));
}

class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(::isatty(2)), start_(Clock::now()) {}
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  void done(const RunResult& r) {
    ++done_;
    char line[512];
    std::snprintf(line, sizeof line, "[%d/%d] %s %s seed %llu: %s %s s%s%s", done_, total_, r.problem.c_str(),
                  r.strategy.c_str(), static_cast<unsigned long long>(r.seed),
                  r.success ? "ok" : ("FAILED (" + r.failedPhase + ")").c_str(), secs(r.solve.time.total).c_str(),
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
void runEach(std::vector<RunResult>& runs, const Options& o, const std::string& tangle, bool canExecute, Progress& progress) {
  struct Active {
    std::size_t run;
    bool executing;
    Clock::time_point start;
    std::size_t mode = 0;  // executing: index into modes
  };
  const std::vector<std::string> modes = graspModesOf(o);
  auto startExecute = [&](std::size_t i, std::size_t mode) {
    const RunResult& r = runs[i];
    return std::make_pair(spawn({tangle, "execute", r.dir, "--grasp", modes[mode]}, r.dir + (mode == 0 ? std::string("/execute.log") : "/execute-" + modes[mode] + ".log")),
                          Active{i, true, Clock::now(), mode});
  };
  std::map<pid_t, Active> active;
  std::size_t next = 0, finished = 0;
  auto startSolve = [&](std::size_t i) {
    RunResult& r = runs[i];
    fs::remove_all(r.dir);  // nothing stale may pass for this run's output
    fs::create_directories(r.dir);
    std::vector<std::string> argv{tangle,        "solve",      r.scenario, "--seed", std::to_string(r.seed),
                                  "--strategy", r.strategy, "--out",     r.dir};
    if (o.timeLimit > 0) {
      argv.push_back("--time-limit");
      argv.push_back(fmt("%.17g", o.timeLimit));
    }
    if (!o.support.empty()) argv.insert(argv.end(), {"--support", o.support});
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
    RunResult& r = runs[a.run];
    const Exit e = decode(status, ru);
    const double wall = std::chrono::duration<double>(Clock::now() - a.start).count();
    if (!a.executing) {
      r.exitCode = e.code;
      r.signal = e.signal;
      r.wall = wall;
      r.cpu = e.cpu;
      readReport(r);
      if (o.execute && canExecute && r.success && !modes.empty()) {
        active.insert(startExecute(a.run, 0));
        continue;
      }
    } else {
      readExecution(r, modes[a.mode], e.signal ? -e.signal : e.code, wall, modes.size() > 1);
      if (a.mode + 1 < modes.size()) {
        active.insert(startExecute(a.run, a.mode + 1));
        continue;
      }
    }
    ++finished;
    progress.done(r);
  }
}

}  // namespace

bool executeAvailable(const std::string& tangle, const std::string& out) {
  const Exit e = runToEnd({tangle, "execute", "--help"}, out + "/execute-probe.log");
  const bool ok = e.code == 0;
  if (!ok)
    std::fprintf(stderr, "tangle-bench: `tangle execute` is not available in %s (%s); physics verdicts skipped\n",
                 tangle.c_str(), oneLine(readText(out + "/execute-probe.log")).substr(0, 200).c_str());
  fs::remove(out + "/execute-probe.log");
  return ok;
}

std::vector<RunResult> runAll(const std::vector<RunSpec>& specs, const Options& o, const std::string& tangle,
                              bool execute, double& seconds) {
  std::vector<RunResult> runs;
  for (const RunSpec& s : specs) {
    RunResult r;
    static_cast<RunSpec&>(r) = s;
    runs.push_back(std::move(r));
  }
  Progress progress(static_cast<int>(runs.size()));
  runEach(runs, o, tangle, execute, progress);
  progress.finish();
  seconds = progress.elapsed();
  return runs;
}

json runBaselines(const Options& o, const std::string& benchRing, const std::string& out) {
  if (::access(benchRing.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "tangle-bench: no bench_ring next to tangle-bench (%s); baselines skipped\n", benchRing.c_str());
    return nullptr;
  }
  std::string list;  // bench_ring knows the built-in problems only
  for (const auto& p : o.problems)
    if (std::find(builtinProblems().begin(), builtinProblems().end(), p) != builtinProblems().end())
      list += (list.empty() ? "" : ",") + p;
  if (list.empty()) {
    std::fprintf(stderr, "tangle-bench: --baselines: bench_ring runs the built-in problems only; none given, skipped\n");
    return nullptr;
  }
  std::vector<std::string> argvRing{benchRing, "--problems", list, "--runs", std::to_string(o.runs), "--seed",
                                    std::to_string(o.seed), "--out", out + "/baselines.md"};
  if (o.timeLimit > 0) {
    argvRing.push_back("--time-limit");
    argvRing.push_back(fmt("%.17g", o.timeLimit));
  }
  std::string cmd;
  for (const auto& a : argvRing) cmd += (cmd.empty() ? "" : " ") + a;
  std::fprintf(stderr, "tangle-bench: baselines: %s (log: %s/logs/baselines.log)\n", cmd.c_str(), out.c_str());
  const auto t0 = Clock::now();
  fs::create_directories(out + "/logs");  // not beside the OMPL logs (DIR/*.log)
  const Exit e = runToEnd(argvRing, out + "/logs/baselines.log");
  const double secsRing = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string table = e.code == 0 ? readText(out + "/baselines.md") : "";
  if (e.code != 0)
    std::fprintf(stderr, "tangle-bench: bench_ring failed (exit %d); see %s/logs/baselines.log\n", e.code, out.c_str());
  return {{"command", argvRing}, {"exit_code", e.code}, {"wall_time", secsRing}, {"table", table}};
}

}  // namespace tangle::bench
