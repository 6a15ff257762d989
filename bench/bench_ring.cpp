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
// --families takeout,changehole,flipreinsert,centerhook [--instances N] [--roadmap FILE]
// [--model FILE]: random valid level-1 instances of each problem type (HookSampler: every hook
// site, both signs, random spin/tilt/offset; TakeOut goals free in front of the card), each
// queried once within --time-limit and its path re-checked (ringPathProblem); success rate,
// times, and how the queries were answered. --no-growth: the roadmap's links only.
#include <ompl/util/Console.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <random>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "planner/object/baselines.hpp"
#include "planner/object/hook_sampler.hpp"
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
std::string roadmapOnly(const std::vector<std::string>& problems, int runs, int reps, std::uint64_t seed,
                        const std::string& roadmapFile) {
  std::ostringstream t;
  t << "| problem | queries | solved | median ms | min ms | max ms | median CPU ms | median checks | median path travel (m) | median poses |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : problems) {
    const Scenario s = loadScenario(sim::sourcePath("scenarios/" + name + ".yaml"));
    auto world = makeRingWorld(s);
    checkScenarioPoses(s, *world);
    auto roadmap = std::make_shared<Roadmap>(Roadmap::load(roadmapFile.empty() ? s.roadmap : roadmapFile));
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

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1)];
}

Problem familyProblem(const std::string& name) {
  for (Problem p : {Problem::TakeOut, Problem::ChangeHole, Problem::FlipReinsert, Problem::CenterHook}) {
    std::string lower = problemName(p);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower == name) return p;
  }
  throw InputError("command line", "--families", "unknown family '" + name + "' (takeout, changehole, flipreinsert, centerhook)");
}

// Random instances per problem type, one query each through `roadmapFile`, re-checked.
std::string families(const std::vector<std::string>& names, int instances, const std::string& model,
                     const std::string& roadmapFile, double limit, std::uint64_t seed, bool growth) {
  auto world = std::make_shared<RingWorld>(sim::loadModel(model), model);
  auto roadmap = std::make_shared<Roadmap>(Roadmap::load(roadmapFile));
  const HookSampler sampler(world);
  std::ostringstream t;
  t << "| family | instances | solved | re-checked | median ms | 90% ms | max ms | median CPU ms | via roadmap links | grown | median grown ms |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t f = 0; f < names.size(); ++f) {
    const Problem problem = familyProblem(names[f]);
    std::mt19937_64 rng(seed * 1000003 + f);
    std::vector<double> ms, cpu, grownMs;
    int solved = 0, verified = 0, linked = 0, grown = 0, made = 0;
    for (int i = 0; i < instances; ++i) {
      const auto inst = sampler.instance(problem, rng);
      if (!inst) throw InputError(model, "", "no " + problemName(problem) + " instance: the geometry has no such site");
      ++made;
      RingPlannerParams params;
      params.growAtQuery = growth;
      RingPlanner p(world, roadmap, params, seed + static_cast<std::uint64_t>(i));
      const double c0 = threadCpuSeconds();
      const auto r = p.query(inst->start, inst->goal, ompl::base::timedPlannerTerminationCondition(limit));
      cpu.push_back((threadCpuSeconds() - c0) * 1e3);
      ms.push_back(r.seconds * 1e3);
      solved += r.solved;
      std::string problemText = r.solved ? ringPathProblem(*world, problem, inst->start, inst->goal, r.path) : r.failure;
      verified += r.solved && problemText.empty();
      if (r.solved && r.grownVertices == 0) ++linked;
      if (r.grownVertices > 0) {
        ++grown;
        grownMs.push_back(r.seconds * 1e3);
      }
      if (!problemText.empty())
        std::fprintf(stderr, "%s #%d (%s -> %s): %s%s\n", names[f].c_str(), i, inst->startSite.c_str(),
                     inst->goalSite.empty() ? "free" : inst->goalSite.c_str(), r.solved ? "RE-CHECK FAILED: " : "", problemText.c_str());
    }
    char b[320];
    std::snprintf(b, sizeof b, "| %s | %d | %d (%.0f%%) | %d | %.2f | %.2f | %.2f | %.2f | %d | %d | %.1f |\n",
                  problemName(problem).c_str(), made, solved, 100.0 * solved / std::max(made, 1), verified, median(ms),
                  percentile(ms, 0.9), *std::max_element(ms.begin(), ms.end()), median(cpu), linked, grown, median(grownMs));
    t << b;
    std::fprintf(stderr, "%s", b);
  }
  return t.str();
}

// The table to stdout and, if given, to `out`.
void emitTable(const std::string& table, const std::string& out) {
  std::fputs(table.c_str(), stdout);
  if (out.empty()) return;
  std::ofstream f(out);
  if (!f) throw InputError(out, "", "cannot write");
  f << table;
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
  std::vector<std::string> familyNames;
  int instances = 50;
  std::string model = sim::sourcePath("models/puzzle/ring_card.xml");
  std::string roadmapFile = sim::sourcePath("scenarios/roadmaps/ring_card.yaml");
  app.add_option("--families", familyNames, "random level-1 instances of these problem types (comma-separated)")
      ->delimiter(',');
  app.add_option("--instances", instances, "with --families: instances per family")->check(CLI::PositiveNumber);
  bool noGrowth = false;
  app.add_flag("--no-growth", noGrowth, "with --families: no query-time growth (the roadmap's links only)");
  app.add_option("--model", model, "with --families: object-only model");
  auto* roadmapOpt = app.add_option("--roadmap", roadmapFile, "with --families or --roadmap-only: roadmap file (default: the shipped one / the scenario's)");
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
    const bool roadmapGiven = roadmapOpt->count() > 0;
    if (!familyNames.empty()) {
      emitTable(families(familyNames, instances, model, roadmapFile, limit, seed, !noGrowth), out);
      return 0;
    }
    if (roadmapOnlyMode) {
      emitTable(roadmapOnly(problems, runs, reps, seed, roadmapGiven ? roadmapFile : ""), out);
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
