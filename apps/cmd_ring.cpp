// `tangle ring SCENARIO.yaml [--planner roadmap|RRTConnect|PRM|LazyPRM|BITstar|KPIECE1]
//   [--sampler uniform|bridge|obstacle] [--runs N] [--seed N] [--time-limit S] [--out DIR]`: level 1 alone.
// --planner roadmap (default): one query through the shipped roadmap (grown at query time when its
// links do not reach: Algorithm 1's RunPlanner, on a copy); writes DIR/ring_path.json
// (world-frame ring poses, densified, and how the query was answered) and prints the timing;
// --keep-grown FILE saves the roadmap the query grew (never the shipped file). With --runs N it runs seeds
// seed..seed+N-1 and prints one line per run and a summary (--out then optional: the first run).
// Any other planner: an OMPL planner from scratch (planner/object/baselines.hpp), N runs (default
// 1, seeds seed..seed+N-1, default limit 30 s each), one line per run and a summary; with --runs
// the roadmap planner's summary follows for comparison. Exit 1 when no run solved.
#include <ompl/util/Console.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/commands.hpp"
#include "planner/object/baselines.hpp"
#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"

namespace tangle::apps {
namespace {

struct RingArgs {
  std::string scenario, out, keepGrown;
  std::string planner = "roadmap", sampler = "uniform";
  std::uint64_t seed = 1;
  int runs = 0;  // 0: not given
  double timeLimit = -1;
};

void writeJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "", "cannot write");
  f << j.dump(1) << "\n";
}

void writeRingPath(const RingArgs& a, const planner::Scenario& s, const planner::RingWorld& world,
                   const planner::Roadmap& roadmap, bool trusted, const planner::RingQueryResult& r, std::uint64_t seed) {
  std::filesystem::create_directories(a.out);
  nlohmann::json j;
  j["scenario"] = a.scenario;
  j["problem"] = planner::problemName(s.problem);
  j["seed"] = seed;
  j["frame"] = "world";
  j["solved"] = r.solved;
  if (!r.solved) j["failure"] = r.failure;
  if (!r.solved) j["failed_phase"] = r.failedPhase;
  j["answered_by"] = r.answeredBy;
  j["seconds"] = r.seconds;
  j["collision_checks"] = r.collisionChecks;
  j["roadmap"] = {{"file", s.roadmap}, {"vertices", roadmap.vertexCount()}, {"edges", roadmap.edgeCount()},
                  {"trusted", trusted},
                  {"path_edges", r.roadmapPathEdges}, {"edges_invalidated", r.edgesInvalidated}};
  j["query_time_growth"] = {{"ran", !r.growthPlanner.empty()}, {"planner", r.growthPlanner},
                            {"grown_vertices", r.grownVertices}, {"grown_edges", r.grownEdges},
                            {"samples", r.growthSamples}, {"seconds", r.growthSeconds}};
  j["card_pose"] = world.cardPose().toArray7();
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& p : r.path) poses.push_back((world.cardPose() * p).toArray7());
  j["poses"] = poses;
  nlohmann::json way = nlohmann::json::array();
  for (const auto& p : r.waypoints) way.push_back((world.cardPose() * p).toArray7());
  j["waypoints"] = way;
  writeJson(a.out + "/ring_path.json", j);
}

void printSummary(const char* who, const planner::RunSummary& m) {
  std::printf("summary %s: %d/%d solved (%.0f%%), median time of successes ", who, m.successes, m.runs,
              100 * m.successRate);
  if (m.medianSuccessSeconds >= 0) std::printf("%.3f s", m.medianSuccessSeconds);
  else std::printf("-");
  std::printf(", median time overall %.3f s\n", m.medianSeconds);
}

// The roadmap planner over `runs` seeds; prints per run when `verbose`. Returns the summary.
planner::RunSummary roadmapRuns(const RingArgs& a, const planner::Scenario& s,
                                const std::shared_ptr<planner::RingWorld>& world, int runs, bool verbose) {
  auto roadmap = std::make_shared<planner::Roadmap>(planner::Roadmap::load(s.roadmap));
  planner::RingPlannerParams params;
  params.resolution = s.resolution;
  const double limit = a.timeLimit > 0 ? a.timeLimit : s.timeLimit;
  std::vector<double> secs;
  std::vector<bool> ok;
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t seed = a.seed + static_cast<std::uint64_t>(i);
    planner::RingPlanner p(world, roadmap, params, seed);
    const auto r = p.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(limit));
    secs.push_back(r.seconds);
    ok.push_back(r.solved);
    if (i == 0 && !a.out.empty()) writeRingPath(a, s, *world, *roadmap, p.trustsRoadmap(), r, seed);
    if (verbose)
      std::printf("run %d roadmap seed %llu: %s in %.2f ms, %zu poses, %ld collision checks, %s%s%s\n", i + 1,
                  static_cast<unsigned long long>(seed), r.solved ? "solved" : "FAILED", r.seconds * 1e3,
                  r.path.size(), r.collisionChecks, r.solved ? r.answeredBy.c_str() : r.failedPhase.c_str(),
                  r.solved ? "" : ": ", r.solved ? "" : r.failure.c_str());
  }
  return planner::summarize(secs, ok);
}

int runRoadmap(const RingArgs& a) {
  const planner::Scenario s = planner::loadScenario(a.scenario);
  auto world = planner::makeRingWorld(s);
  planner::checkScenarioPoses(s, *world);
  if (a.runs > 0) {
    const auto m = roadmapRuns(a, s, world, a.runs, true);
    printSummary("roadmap", m);
    return m.successes ? 0 : 1;
  }
  if (a.out.empty()) throw InputError("command line", "--out", "required with --planner roadmap (unless --runs)");
  auto roadmap = std::make_shared<planner::Roadmap>(planner::Roadmap::load(s.roadmap));
  planner::RingPlannerParams params;
  params.resolution = s.resolution;
  planner::RingPlanner planner(world, roadmap, params, a.seed);
  const double limit = a.timeLimit > 0 ? a.timeLimit : s.timeLimit;
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(limit));
  writeRingPath(a, s, *world, *roadmap, planner.trustsRoadmap(), r, a.seed);
  if (!a.keepGrown.empty()) {
    if (r.grownRoadmap) {
      planner::Roadmap kept = *r.grownRoadmap;
      kept.notes.push_back("grown at query time by tangle ring " + a.scenario + " --seed " + std::to_string(a.seed));
      kept.save(a.keepGrown);
      std::printf("grown roadmap (%d vertices, %d edges) -> %s\n", kept.vertexCount(), kept.edgeCount(), a.keepGrown.c_str());
    } else {
      std::printf("the query did not grow the roadmap; %s not written\n", a.keepGrown.c_str());
    }
  }
  if (!r.solved) {
    std::fprintf(stderr, "tangle: %s: no ring path (%s): %s (%.3f s)\n", a.scenario.c_str(), r.failedPhase.c_str(),
                 r.failure.c_str(), r.seconds);
    return 1;
  }
  std::printf("%s: ring path of %zu poses (%zu waypoints) in %.2f ms, %ld collision checks, %s", s.name.c_str(),
              r.path.size(), r.waypoints.size(), r.seconds * 1e3, r.collisionChecks, r.answeredBy.c_str());
  if (r.grownVertices) std::printf(" (+%d vertices in %.3f s, %d samples)", r.grownVertices, r.growthSeconds, r.growthSamples);
  std::printf(" -> %s/ring_path.json\n", a.out.c_str());
  return 0;
}

int runBaselines(const RingArgs& a) {
  const planner::Scenario s = planner::loadScenario(a.scenario);
  auto world = planner::makeRingWorld(s);
  planner::checkScenarioPoses(s, *world);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  planner::BaselineOptions o;
  o.planner = a.planner;
  o.sampler = a.sampler;
  o.timeLimit = a.timeLimit > 0 ? a.timeLimit : 30;
  o.params.resolution = s.resolution;
  const int runs = std::max(a.runs, 1);
  std::vector<double> secs;
  std::vector<bool> ok;
  nlohmann::json all = nlohmann::json::array();
  std::printf("%s (%s): %s, sampler %s, %d run(s), limit %.1f s each, OMPL seed %u\n", s.name.c_str(),
              planner::problemName(s.problem).c_str(), a.planner.c_str(), a.sampler.c_str(), runs, o.timeLimit,
              planner::seedOmplOnce(a.seed));
  for (int i = 0; i < runs; ++i) {
    o.seed = a.seed + static_cast<std::uint64_t>(i);
    const auto r = planner::runBaseline(world, s.ringStart, s.ringGoal, o);
    secs.push_back(r.seconds);
    ok.push_back(r.solved);
    std::printf("run %d %s/%s seed %llu: %s in %.3f s (%.3f s CPU; %s), %zu path states, %ld collision checks%s\n",
                i + 1, r.planner.c_str(), r.sampler.c_str(), static_cast<unsigned long long>(r.seed),
                r.solved ? "solved" : "FAILED", r.seconds, r.cpuSeconds, r.status.c_str(), r.path.size(), r.collisionChecks,
                r.overran ? " [OVERRAN the limit]" : "");
    std::fflush(stdout);
    nlohmann::json p = nlohmann::json::array();
    for (const auto& x : r.path) p.push_back((world->cardPose() * x).toArray7());
    all.push_back({{"planner", r.planner}, {"sampler", r.sampler}, {"seed", r.seed}, {"solved", r.solved},
                   {"status", r.status}, {"seconds", r.seconds}, {"cpu_seconds", r.cpuSeconds}, {"overran", r.overran},
                   {"collision_checks", r.collisionChecks}, {"path_world", p}});
  }
  const auto m = planner::summarize(secs, ok);
  printSummary(a.planner.c_str(), m);
  if (a.runs > 0) printSummary("roadmap", roadmapRuns(a, s, world, runs, false));
  if (!a.out.empty()) {
    std::filesystem::create_directories(a.out);
    writeJson(a.out + "/baseline_runs.json",
              {{"scenario", a.scenario}, {"problem", planner::problemName(s.problem)}, {"frame", "world"},
               {"time_limit", o.timeLimit}, {"runs", all}});
  }
  return m.successes ? 0 : 1;
}

}  // namespace

void addRingCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("ring", "plan the ring alone through the roadmap (level 1), or with an OMPL baseline");
  auto a = std::make_shared<RingArgs>();
  cmd->add_option("scenario", a->scenario, "scenario YAML")->required();
  cmd->add_option("--planner", a->planner, "roadmap (default) or RRTConnect, PRM, LazyPRM, BITstar, KPIECE1");
  cmd->add_option("--sampler", a->sampler, "valid-state sampler of a baseline: uniform (default), bridge, obstacle");
  cmd->add_option("--runs", a->runs, "number of runs (seeds seed..seed+N-1); prints a summary")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", a->seed, "random seed (first of the runs)");
  cmd->add_option("--time-limit", a->timeLimit, "seconds per run (default: the scenario's; baselines 30)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", a->out, "output folder (required for a single roadmap run)");
  cmd->add_option("--keep-grown", a->keepGrown, "save the roadmap grown at query time to this file (single roadmap run)");
  cmd->callback([a] {
    const auto& planners = planner::baselinePlanners();
    const auto& samplers = planner::baselineSamplers();
    if (a->planner != "roadmap" && std::find(planners.begin(), planners.end(), a->planner) == planners.end())
      throw InputError("command line", "--planner",
                       "unknown planner '" + a->planner + "' (roadmap, RRTConnect, PRM, LazyPRM, BITstar, KPIECE1)");
    if (std::find(samplers.begin(), samplers.end(), a->sampler) == samplers.end())
      throw InputError("command line", "--sampler", "unknown sampler '" + a->sampler + "' (uniform, bridge, obstacle)");
    if (!a->keepGrown.empty() && (a->planner != "roadmap" || a->runs > 0))
      throw InputError("command line", "--keep-grown", "only with a single roadmap run (no --runs, --planner roadmap)");
    std::error_code ec;
    if (!a->keepGrown.empty() && std::filesystem::equivalent(a->keepGrown, planner::loadScenario(a->scenario).roadmap, ec))
      throw InputError("command line", "--keep-grown", "is the scenario's own roadmap; a query never overwrites it");
    const int rc = a->planner == "roadmap" ? runRoadmap(*a) : runBaselines(*a);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tangle::apps
