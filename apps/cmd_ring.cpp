// `tangle ring SCENARIO.yaml [--seed N] [--time-limit S] --out DIR`: level 1 alone. Writes
// DIR/ring_path.json (world-frame ring poses, densified) and prints the timing.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/commands.hpp"
#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"

namespace tangle::apps {
namespace {

struct RingArgs {
  std::string scenario, out;
  std::uint64_t seed = 1;
  double timeLimit = -1;
};

void writeJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "", "cannot write");
  f << j.dump(1) << "\n";
}

int run(const RingArgs& a) {
  const planner::Scenario s = planner::loadScenario(a.scenario);
  auto world = planner::makeRingWorld(s);
  planner::checkScenarioPoses(s, *world);
  auto roadmap = std::make_shared<planner::Roadmap>(planner::Roadmap::load(s.roadmap));
  planner::RingPlannerParams params;
  params.resolution = s.resolution;
  planner::RingPlanner planner(world, roadmap, params, a.seed);
  const double limit = a.timeLimit > 0 ? a.timeLimit : s.timeLimit;
  const auto r = planner.query(s.ringStart, s.ringGoal, ompl::base::timedPlannerTerminationCondition(limit));
  std::filesystem::create_directories(a.out);
  nlohmann::json j;
  j["scenario"] = a.scenario;
  j["problem"] = planner::problemName(s.problem);
  j["seed"] = a.seed;
  j["frame"] = "world";
  j["solved"] = r.solved;
  if (!r.solved) j["failure"] = r.failure;
  j["seconds"] = r.seconds;
  j["collision_checks"] = r.collisionChecks;
  j["roadmap"] = {{"file", s.roadmap}, {"vertices", roadmap->vertexCount()}, {"edges", roadmap->edgeCount()},
                  {"path_edges", r.roadmapPathEdges}, {"edges_invalidated", r.edgesInvalidated}};
  j["card_pose"] = world->cardPose().toArray7();
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& p : r.path) poses.push_back((world->cardPose() * p).toArray7());
  j["poses"] = poses;
  nlohmann::json way = nlohmann::json::array();
  for (const auto& p : r.waypoints) way.push_back((world->cardPose() * p).toArray7());
  j["waypoints"] = way;
  writeJson(a.out + "/ring_path.json", j);
  if (!r.solved) {
    std::fprintf(stderr, "tangle ring: %s: no ring path: %s (%.3f s)\n", a.scenario.c_str(), r.failure.c_str(), r.seconds);
    return 1;
  }
  std::printf("%s: ring path of %zu poses (%zu waypoints) in %.2f ms, %ld collision checks -> %s/ring_path.json\n",
              s.name.c_str(), r.path.size(), r.waypoints.size(), r.seconds * 1e3, r.collisionChecks, a.out.c_str());
  return 0;
}

}  // namespace

void addRingCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("ring", "plan the ring alone through the roadmap (level 1)");
  auto a = std::make_shared<RingArgs>();
  cmd->add_option("scenario", a->scenario, "scenario YAML")->required();
  cmd->add_option("--seed", a->seed, "random seed (shortcutting)");
  cmd->add_option("--time-limit", a->timeLimit, "seconds (default: the scenario's)")->check(CLI::PositiveNumber);
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->callback([a] {
    const int rc = run(*a);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tangle::apps
