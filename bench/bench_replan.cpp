// bench_replan: how often replanning recovers from a disturbance (docs/robustness.md).
//   bench_replan [--problems LIST|all] [--slips N] [--card-pushes N] [--magnitude M] [--jobs J]
//                [--replan-time-limit S] --out DIR
// Per problem: one solve (seed 1, lazy), then N seeded ring slips (the ring slides M metres
// through the holding gripper, either sense) and N seeded card pushes (M metres in a direction
// uniform on the sphere), each at a time uniform in 20-70 % of the motion, each played in physics
// with replanning. A push stops at contact (exec/executor.hpp), so what was applied is recorded.
// Every run is a forked child of the process that solved the problem, so a run's result depends
// on its seed alone, not on --jobs or on the runs before it. Writes DIR/results.json and
// DIR/table.md (also printed). Exit: 0 done, 2 bad input, 3 internal error.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "exec/executor.hpp"
#include "planner/manipulation/replan.hpp"
#include "planner/manipulation/two_level.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string> kProblems{"takeout", "flipreinsert", "changehole", "centerhook"};

struct Options {
  std::vector<std::string> problems;
  int slips = 20, cardPushes = 5, jobs = 1;
  double magnitude = 0.01, replanTimeLimit = -1;  // <= 0: the scenario's time limit
  std::string out;
  std::vector<std::string> only;  // "slip:5": run just these trials (to look at one again)
};

struct Trial {
  std::string kind;  // "slip" or "card"
  int seed = 0;
};

// The disturbance of trial (kind, seed): its own generator, so nothing else shifts it.
tangle::exec::DisturbanceSpec disturbanceFor(const Trial& tr, double magnitude) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(tr.seed) * 7919u + (tr.kind == "card" ? 17u : 0u));
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss;
  tangle::exec::DisturbanceSpec ds;
  ds.t = -1;
  ds.fraction = 0.2 + 0.5 * uni(rng);
  if (tr.kind == "slip") {
    ds.target = tangle::exec::DisturbanceSpec::Target::Ring;
    ds.bySlip = true;
    ds.slip = uni(rng) < 0.5 ? -magnitude : magnitude;
  } else {
    ds.target = tangle::exec::DisturbanceSpec::Target::Card;
    Eigen::Vector3d dir(gauss(rng), gauss(rng), gauss(rng));
    ds.offset = magnitude * dir.normalized();
  }
  return ds;
}

json runTrial(const tangle::plan::Plan& plan, const std::string& sceneXml, const tangle::exec::Replanner& replanner,
              const Trial& tr, double magnitude) {
  const auto ds = disturbanceFor(tr, magnitude);
  tangle::exec::ExecOptions eo;
  eo.disturbances = {ds};
  eo.replanner = replanner;
  const auto r = tangle::exec::execute(plan, sceneXml, eo, nullptr);
  json j = r.toJson();
  json out = {{"kind", tr.kind},
              {"seed", tr.seed},
              {"fraction", ds.fraction},
              {"offset_m", {ds.offset.x(), ds.offset.y(), ds.offset.z()}},
              {"slip_m", ds.slip},
              {"passed", r.passed},
              {"reasons", r.reasons},
              {"disturbances", j["disturbances"]},
              {"replans", j["replans"]},
              {"final_ring", j["final_ring"]},
              {"max_penetration_m", r.maxPenetration},
              {"penetration_pair", r.penetrationPair}};
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string num(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "—";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Solves `problem` and runs its trials in forked children, at most o.jobs at a time; each
// child writes DIR/runs/<problem>-<kind>-<seed>.json. Runs in a process of its own.
int runProblem(const std::string& problem, const Options& o) {
  const auto s = tangle::planner::loadScenario(tangle::sim::sourcePath("scenarios/" + problem + ".yaml"));
  const fs::path dir = fs::path(o.out) / "runs";
  ompl::RNG::setSeed(1);
  tangle::planner::SolveOptions so;
  so.seed = 1;
  so.savedSceneXml = (fs::path(o.out) / (problem + "-scene.xml")).string();
  const auto solved = tangle::planner::solveTwoLevel(s, so);
  if (!solved.success()) {
    std::fprintf(stderr, "%s: the undisturbed solve failed: %s\n", problem.c_str(), solved.report.failure.c_str());
    return 1;
  }
  const tangle::plan::Plan& plan = solved.plan;
  tangle::planner::SolveOptions ro = so;
  ro.timeLimit = o.replanTimeLimit > 0 ? o.replanTimeLimit : s.timeLimit;
  const auto replanner = tangle::planner::makeReplanner(solved.context, ro);
  std::vector<Trial> trials;
  for (int k = 1; k <= o.slips; ++k) trials.push_back({"slip", k});
  for (int k = 1; k <= o.cardPushes; ++k) trials.push_back({"card", k});
  if (!o.only.empty())
    std::erase_if(trials, [&](const Trial& tr) {
      return std::find(o.only.begin(), o.only.end(), tr.kind + ":" + std::to_string(tr.seed)) == o.only.end();
    });
  std::set<pid_t> active;
  auto reap = [&] {
    int status = 0;
    const pid_t p = ::wait(&status);
    if (p > 0) active.erase(p);
  };
  for (const Trial& tr : trials) {
    while (static_cast<int>(active.size()) >= o.jobs) reap();
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      int rc = 0;
      try {
        json j = runTrial(plan, so.savedSceneXml, replanner, tr, o.magnitude);
        j["problem"] = problem;
        std::ofstream(dir / (problem + "-" + tr.kind + "-" + std::to_string(tr.seed) + ".json")) << j.dump(1);
        const json& rp = j["replans"];
        std::printf("%s %s %d: %s, %s, %zu replan(s)%s\n", problem.c_str(), tr.kind.c_str(), tr.seed,
                    j["disturbances"].empty() ? "no disturbance" : j["disturbances"][0]["text"].get<std::string>().c_str(),
                    j["passed"].get<bool>() ? "passed" : "FAILED", rp.size(),
                    rp.empty() ? "" : (rp.back()["success"].get<bool>() ? "" : (" — " + rp.back()["failure"].get<std::string>()).c_str()));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s %s %d: %s\n", problem.c_str(), tr.kind.c_str(), tr.seed, e.what());
        rc = 3;
      }
      std::fflush(nullptr);
      ::_exit(rc);
    }
    active.insert(pid);
  }
  while (!active.empty()) reap();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  CLI::App app{"bench_replan: replanning after seeded disturbances, in physics"};
  Options o;
  std::string problems = "all";
  app.add_option("--problems", problems, "comma-separated: takeout,flipreinsert,changehole,centerhook or all");
  app.add_option("--slips", o.slips, "ring slips per problem")->check(CLI::NonNegativeNumber);
  app.add_option("--card-pushes", o.cardPushes, "card pushes per problem")->check(CLI::NonNegativeNumber);
  app.add_option("--magnitude", o.magnitude, "m of each slip / push")->check(CLI::Range(0.0005, 0.1));
  app.add_option("--jobs", o.jobs, "runs at a time")->check(CLI::Range(1, 64));
  app.add_option("--replan-time-limit", o.replanTimeLimit, "s per replan (default: the scenario's time limit)")
      ->check(CLI::PositiveNumber);
  app.add_option("--only", o.only, "just these trials, e.g. slip:5,card:3")->delimiter(',');
  app.add_option("--out", o.out, "output folder")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    std::stringstream ss(problems == "all" ? "takeout,flipreinsert,changehole,centerhook" : problems);
    for (std::string p; std::getline(ss, p, ',');) {
      if (std::find(kProblems.begin(), kProblems.end(), p) == kProblems.end())
        throw tangle::InputError("command line", "--problems", "unknown problem '" + p + "'");
      o.problems.push_back(p);
    }
    if (o.slips + o.cardPushes == 0) throw tangle::InputError("command line", "--slips", "no runs asked for");
    fs::create_directories(fs::path(o.out) / "runs");
  } catch (const tangle::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  for (const std::string& p : o.problems) {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      int rc = 3;
      try {
        rc = runProblem(p, o);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", p.c_str(), e.what());
      }
      std::fflush(nullptr);
      ::_exit(rc);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "%s: gave no runs (exit %d)\n", p.c_str(), WIFEXITED(status) ? WEXITSTATUS(status) : -1);
      return 3;
    }
  }

  // Collect and tabulate.
  json all = json::array();
  std::ostringstream t;
  t << "| problem | disturbance | runs | replanned | reached the goal (verdict passed) | replans ok / tried | "
       "median applied (mm) | stopped by contact | median replan (s) | max replan (s) |\n"
       "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  std::vector<double> allSecs;
  for (const std::string& p : o.problems) {
    for (const std::string kind : {"slip", "card"}) {
      const int n = kind == std::string("slip") ? o.slips : o.cardPushes;
      if (n == 0) continue;
      int replanned = 0, passed = 0, ok = 0, tried = 0, stopped = 0, runs = 0;
      std::vector<double> secs, applied;
      for (int k = 1; k <= n; ++k) {
        std::ifstream in(fs::path(o.out) / "runs" / (p + "-" + kind + "-" + std::to_string(k) + ".json"));
        if (!in) continue;
        const json j = json::parse(in);
        all.push_back(j);
        ++runs;
        passed += j["passed"].get<bool>();
        replanned += !j["replans"].empty();
        for (const auto& r : j["replans"]) {
          ++tried;
          ok += r["success"].get<bool>();
          secs.push_back(r["seconds"].get<double>());
        }
        for (const auto& d : j["disturbances"]) {
          applied.push_back(d["applied_m"].get<double>() * 1e3);
          stopped += !d["stopped_by"].get<std::string>().empty();
        }
      }
      allSecs.insert(allSecs.end(), secs.begin(), secs.end());
      const std::string what = kind == std::string("slip") ? "ring slip " + num(o.magnitude * 1e3, "%.0f") + " mm"
                                                          : "card push " + num(o.magnitude * 1e3, "%.0f") + " mm";
      t << "| " << p << " | " << what << " | " << runs << " | " << replanned << " | " << passed << " (" << num(runs ? 100.0 * passed / runs : 0, "%.0f")
        << " %) | " << ok << " / " << tried << " | " << num(median(applied), "%.1f") << " | " << stopped << " | "
        << num(median(secs)) << " | " << num(secs.empty() ? std::nan("") : *std::max_element(secs.begin(), secs.end()))
        << " |\n";
    }
  }
  t << "\nMedian replanning time over all replans: " << num(median(allSecs)) << " s (" << allSecs.size() << " replans).\n";
  std::ofstream(fs::path(o.out) / "results.json") << json{{"runs", all}, {"magnitude_m", o.magnitude},
                                                          {"replan_time_limit_s", o.replanTimeLimit > 0 ? json(o.replanTimeLimit) : json("scenario")}}
                                                         .dump(1);
  std::ofstream(fs::path(o.out) / "table.md") << t.str();
  std::printf("\n%s", t.str().c_str());
  return 0;
}
