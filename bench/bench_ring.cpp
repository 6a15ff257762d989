// bench_ring: level 1 against single-query OMPL planners run from scratch, on the shipped
// scenarios. Prints a Markdown table: problem x planner (+ valid-state sampler) -> success rate,
// median time of successes, median time overall; and our roadmap planner over the same seeds.
//   bench_ring [--runs N] [--time-limit S] [--planners a,b,...] [--samplers a,b,...]
//              [--problems takeout,...] [--seed N] [--out FILE.md] [--roadmap-only [--reps R]]
// Progress goes to stderr; the table to stdout (and FILE.md).
// --roadmap-only: no baselines; our planner's pure query (RingQueryResult::seconds, world and
// roadmap loaded once per problem) over seeds seed..seed+runs-1, each seed repeated R times
// (default 1), with median/min/max wall time, median thread CPU time (robust to a loaded
// machine), collision checks and path length — the figures of docs/ring-planner.md.
#include <ompl/util/Console.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "planner/object/baselines.hpp"
#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

using namespace tangle;
using namespace tangle::planner;

namespace {

std::string seconds(double s) {
  if (s < 0) return "-";
  char b[32];
  if (s < 1) std::snprintf(b, sizeof b, "%.1f ms", s * 1e3);
  else std::snprintf(b, sizeof b, "%.2f s", s);
  return b;
}

std::string row(const std::string& problem, const std::string& who, const RunSummary& m, double medianCpu,
                const std::string& note) {
  char rate[48];
  std::snprintf(rate, sizeof rate, "%d/%d (%.0f%%)", m.successes, m.runs, 100 * m.successRate);
  return "| " + problem + " | " + who + " | " + rate + " | " + seconds(m.medianSuccessSeconds) + " | " +
         seconds(m.medianSeconds) + " | " + seconds(medianCpu) + " | " + note + " |\n";
}

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Ring travel of the shortcut path (the quality the query optimises), m.
double pathTravel(const std::vector<sim::Pose>& w, double radius) {
  double t = 0;
  for (size_t i = 0; i + 1 < w.size(); ++i) t += ringTravel(w[i], w[i + 1], radius);
  return t;
}

// Our planner alone, `runs` seeds x `reps` repetitions per problem; one Markdown row each.
std::string roadmapOnly(const std::vector<std::string>& problems, int runs, int reps, std::uint64_t seed) {
  std::ostringstream t;
  t << "| problem | queries | solved | median ms | min ms | max ms | median CPU ms | median checks | median path travel (m) | median poses |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : problems) {
    const Scenario s = loadScenario(sim::sourcePath("scenarios/" + name + ".yaml"));
    auto world = makeRingWorld(s);
    checkScenarioPoses(s, *world);
    auto roadmap = std::make_shared<Roadmap>(Roadmap::load(s.roadmap));
    RingPlannerParams params;
    params.resolution = s.resolution;
    std::vector<double> ms, cpu, checks, travel, poses;
    int solved = 0;
    for (int i = 0; i < runs; ++i)
      for (int k = 0; k < reps; ++k) {
        RingPlanner p(world, roadmap, params, seed + static_cast<std::uint64_t>(i));
        const double c0 = threadCpuSeconds();
        const auto r = p.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
        cpu.push_back((threadCpuSeconds() - c0) * 1e3);
        ms.push_back(r.seconds * 1e3);
        solved += r.solved;
        checks.push_back(static_cast<double>(r.collisionChecks));
        travel.push_back(pathTravel(r.waypoints, world->ringRadius()));
        poses.push_back(static_cast<double>(r.path.size()));
      }
    char b[256];
    std::snprintf(b, sizeof b, "| %s | %zu | %d | %.2f | %.2f | %.2f | %.2f | %.0f | %.4f | %.0f |\n",
                  problemName(s.problem).c_str(), ms.size(), solved, median(ms),
                  *std::min_element(ms.begin(), ms.end()), *std::max_element(ms.begin(), ms.end()), median(cpu),
                  median(checks), median(travel), median(poses));
    t << b;
    std::fprintf(stderr, "%s", b);
  }
  return t.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_ring: the roadmap planner against OMPL planners from scratch"};
  int runs = 5;
  double limit = 30;
  std::uint64_t seed = 1;
  std::vector<std::string> planners = baselinePlanners(), samplers{"uniform"};
  std::vector<std::string> problems{"takeout", "flipreinsert", "changehole", "centerhook"};
  std::string out;
  bool roadmapOnlyMode = false;
  int reps = 1;
  app.add_flag("--roadmap-only", roadmapOnlyMode, "only our roadmap planner's query times (no baselines)");
  app.add_option("--reps", reps, "with --roadmap-only: repetitions of each seed")->check(CLI::PositiveNumber);
  app.add_option("--runs", runs, "runs (seeds) per cell")->check(CLI::PositiveNumber);
  app.add_option("--time-limit", limit, "seconds per baseline run")->check(CLI::PositiveNumber);
  app.add_option("--planners", planners, "comma-separated OMPL planners")->delimiter(',');
  app.add_option("--samplers", samplers, "comma-separated valid-state samplers")->delimiter(',');
  app.add_option("--problems", problems, "comma-separated scenario names (scenarios/NAME.yaml)")->delimiter(',');
  app.add_option("--seed", seed, "first seed");
  app.add_option("--out", out, "also write the table to this Markdown file");
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    for (const auto& p : planners)
      if (std::find(baselinePlanners().begin(), baselinePlanners().end(), p) == baselinePlanners().end())
        throw InputError("command line", "--planners", "unknown planner '" + p + "'");
    for (const auto& s : samplers)
      if (std::find(baselineSamplers().begin(), baselineSamplers().end(), s) == baselineSamplers().end())
        throw InputError("command line", "--samplers", "unknown sampler '" + s + "'");
    if (roadmapOnlyMode) {
      const std::string table = roadmapOnly(problems, runs, reps, seed);
      std::fputs(table.c_str(), stdout);
      if (!out.empty()) {
        std::ofstream f(out);
        if (!f) throw InputError(out, "", "cannot write");
        f << table;
      }
      return 0;
    }
    std::ostringstream table;
    table << "| problem | planner | solved | median time (successes) | median time (all runs) | median CPU (all runs) | note |\n"
          << "|---|---|---|---|---|---|---|\n";
    std::fprintf(stderr, "OMPL seed %u; %d runs per cell, %.1f s limit\n", seedOmplOnce(seed), runs, limit);
    for (const auto& name : problems) {
      const Scenario s = loadScenario(sim::sourcePath("scenarios/" + name + ".yaml"));
      auto world = makeRingWorld(s);
      checkScenarioPoses(s, *world);
      const std::string problem = problemName(s.problem);
      // Ours: the shipped roadmap, the same seeds.
      auto roadmap = std::make_shared<Roadmap>(Roadmap::load(s.roadmap));
      RingPlannerParams params;
      params.resolution = s.resolution;
      std::vector<double> secs;
      std::vector<bool> ok;
      for (int i = 0; i < runs; ++i) {
        RingPlanner p(world, roadmap, params, seed + static_cast<std::uint64_t>(i));
        const auto r = p.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(s.timeLimit));
        secs.push_back(r.seconds);
        ok.push_back(r.solved);
      }
      table << row(problem, "**roadmap (ours)**", summarize(secs, ok), -1, std::to_string(roadmap->vertexCount()) + "-vertex shipped roadmap");
      std::fprintf(stderr, "%s roadmap: median %.2f ms\n", problem.c_str(), summarize(secs, ok).medianSeconds * 1e3);
      for (const auto& planner : planners)
        for (const auto& sampler : samplers) {
          BaselineOptions o;
          o.planner = planner;
          o.sampler = sampler;
          o.timeLimit = limit;
          o.params.resolution = s.resolution;
          secs.clear();
          ok.clear();
          int overran = 0, unverified = 0, samplerUsed = 0;
          std::vector<double> cpu;
          for (int i = 0; i < runs; ++i) {
            o.seed = seed + static_cast<std::uint64_t>(i);
            const auto r = runBaseline(world, s.ringStart, s.ringGoal, o);
            secs.push_back(r.seconds);
            cpu.push_back(r.cpuSeconds);
            ok.push_back(r.solved);
            overran += r.overran;
            unverified += r.exact && !r.verified;
            samplerUsed += r.validSamplersAllocated > 0;
            std::fprintf(stderr, "%s %s/%s seed %llu: %s %.3f s, %.3f s CPU (%s)\n", problem.c_str(), planner.c_str(),
                         sampler.c_str(), static_cast<unsigned long long>(o.seed), r.solved ? "solved" : "failed",
                         r.seconds, r.cpuSeconds, r.status.c_str());
          }
          std::string note;
          if (!samplerUsed && sampler != "uniform") note += "sampler unused by this planner; ";
          if (overran) note += std::to_string(overran) + " run(s) overran the limit; ";
          if (unverified) note += std::to_string(unverified) + " path(s) rejected by checkRingMotion; ";
          if (!note.empty()) note.resize(note.size() - 2);
          table << row(problem, planner + " (" + sampler + ")", summarize(secs, ok), median(cpu), note);
        }
    }
    std::fputs(table.str().c_str(), stdout);
    if (!out.empty()) {
      std::ofstream f(out);
      if (!f) throw InputError(out, "", "cannot write");
      f << table.str();
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "bench_ring: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_ring: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
