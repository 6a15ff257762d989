// `tangle instances FAMILY|all --count N --seed S --out DIR [--template SCENARIO] [--model OBJECT_MODEL]
//   [--scene SCENE] [--roadmap FILE] [--level1-only]`: random valid instances of the problem class as
// ordinary scenario files, DIR/<family>/<family>-<k>.yaml (k = 1..N), for `tangle solve`,
// `tangle ring` and the benchmarks. FAMILY is takeout, changehole, flipreinsert or centerhook.
// The ring poses come from planner/object's HookSampler (every hook site, both signs, random
// spin/tilt/offset; TakeOut goals free in front of the card, where the shipped goal is); each
// pose is also checked in the robot scene: at least one of the 24 grasps of either arm must
// reach it by IK from the home posture with the gripper closed and nothing else touching
// (--level1-only skips this, e.g. for a variant puzzle the robot scene does not hold).
// Everything else (scene, card pose, roadmap, limits) comes from the template scenario
// (default scenarios/takeout.yaml). One generator seeded by --seed and the family: same seed,
// same files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "apps/commands.hpp"
#include "planner/manipulation/solve_context.hpp"
#include "planner/motion/follower.hpp"
#include "planner/object/hook_sampler.hpp"
#include "sim/error.hpp"
#include "sim/puzzle.hpp"

namespace tangle::apps {
namespace {

namespace fs = std::filesystem;
using planner::Problem;

// Draws per instance before the family is declared out of reach (each draw is one HookSampler
// instance; most are reachable, a few sites at the card's far side are not for every spin).
constexpr int kDrawsPerInstance = 200;

struct InstancesArgs {
  std::string family, out, templ, model, scene, roadmap;
  int count = 10;
  std::uint64_t seed = 1;
  bool level1Only = false;
};

const std::vector<std::pair<std::string, Problem>>& families() {
  static const std::vector<std::pair<std::string, Problem>> f{{"takeout", Problem::TakeOut},
                                                              {"changehole", Problem::ChangeHole},
                                                              {"flipreinsert", Problem::FlipReinsert},
                                                              {"centerhook", Problem::CenterHook}};
  return f;
}

std::string poseText(const sim::Pose& p) {
  char b[256];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]", p.p.x(), p.p.y(), p.p.z(), p.q.w(),
                p.q.x(), p.q.y(), p.q.z());
  return b;
}

// A path as the scenario file in `dir` should name it: relative, so a folder of instances moves
// with the tree it was made in.
// (Absolute when the two share no top folder: /tmp/x naming /work/tree/models/...)
std::string relativeTo(const std::string& file, const fs::path& dir) {
  const fs::path f = fs::absolute(file), d = fs::weakly_canonical(fs::absolute(dir));
  if (std::next(f.begin()) == f.end() || std::next(d.begin()) == d.end() || *std::next(f.begin()) != *std::next(d.begin()))
    return f.generic_string();
  return fs::relative(f, d).generic_string();
}

// Whether either arm holds the ring at `card` (card frame) with some grasp: IK from the home
// posture converges, and with the fingers closed on the tube the scene is clear of everything but
// that gripper touching the ring.
class Reach {
 public:
  explicit Reach(std::shared_ptr<const planner::ManipWorld> w) : w_(std::move(w)), d_(w_->scratchData()) {}

  bool graspable(const sim::Pose& card) {
    const sim::Pose ring = w_->cardPose() * card;
    for (planner::Arm arm : {planner::Arm::Right, planner::Arm::Left})
      for (const planner::Grasp& g : w_->grasps()) {
        std::vector<double> state = w_->homeQpos();
        w_->setRing(state, ring);
        if (!planner::graspIk(*w_, d_.get(), arm, g, ring, state)) continue;
        w_->robot().setFingers(state, arm, g.closedFinger);
        if (w_->checkFollow(state, arm).valid) return true;
      }
    return false;
  }

 private:
  std::shared_ptr<const planner::ManipWorld> w_;
  sim::DataPtr d_;
};

void writeScenario(const fs::path& file, const std::string& family, int k, const planner::Scenario& t,
                   const planner::RingInstance& inst, const InstancesArgs& a) {
  const fs::path dir = file.parent_path();
  std::ostringstream y;
  y << "# Random " << planner::problemName(inst.problem) << " instance " << k << " of `tangle instances " << family
    << " --seed " << a.seed << "`: from " << inst.startSite << (inst.startSite.empty() ? "free" : "") << " to "
    << (inst.goalSite.empty() ? "a free pose" : inst.goalSite) << ". Poses in the card frame.\n";
  y << "name: " << family << "-" << k << "\n";
  y << "problem: " << planner::problemName(inst.problem) << "\n";
  y << "description: \"" << planner::problemName(inst.problem) << " from " << inst.startSite << " to "
    << (inst.goalSite.empty() ? "free" : inst.goalSite) << " (seed " << a.seed << ")\"\n";
  y << "scene_model: " << relativeTo(t.sceneModel, dir) << "\n";
  y << "object_model: " << relativeTo(t.objectModel, dir) << "\n";
  y << "roadmap: " << relativeTo(t.roadmap, dir) << "\n";
  if (t.hasCardPose) y << "card_pose: " << poseText(t.cardPose) << "\n";
  y << "ring:\n";
  y << "  start: " << poseText(inst.start) << "\n";
  y << "  goal: " << poseText(inst.goal) << "\n";
  y << "  start_support: " << plan::name(t.startSupport) << "\n";
  y << "  goal_support: " << plan::name(t.goalSupport) << "\n";
  y << "planning:\n";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", t.resolution);
  y << "  resolution: " << b << "\n";
  std::snprintf(b, sizeof b, "%.6g", t.timeLimit);
  y << "  time_limit: " << b << "\n";
  if (!t.camera.empty()) y << "camera: " << t.camera << "\n";
  std::ofstream f(file);
  if (!f) throw InputError(file.string(), "", "cannot write");
  f << y.str();
}

int runInstances(InstancesArgs a) {
  if (a.templ.empty()) a.templ = sim::sourcePath("scenarios/takeout.yaml");
  planner::Scenario t = planner::loadScenario(a.templ);
  if (!t.obstacles.empty()) throw InputError(a.templ, "obstacles", "a template for random instances has no obstacles");
  auto canonical = [](const std::string& p, const std::string& option) {
    if (!fs::exists(p)) throw InputError(p, option, "no such file");
    return fs::canonical(p).string();
  };
  if (!a.model.empty()) t.objectModel = canonical(a.model, "--model");
  if (!a.scene.empty()) t.sceneModel = canonical(a.scene, "--scene");
  if (!a.roadmap.empty()) t.roadmap = canonical(a.roadmap, "--roadmap");
  std::vector<std::pair<std::string, Problem>> chosen;
  for (const auto& f : families())
    if (a.family == "all" || a.family == f.first) chosen.push_back(f);
  if (chosen.empty())
    throw InputError("command line", "FAMILY", "unknown family '" + a.family + "' (takeout, changehole, flipreinsert, centerhook, all)");

  planner::SolveContext ctx(t);
  const auto ringWorld = ctx.ringWorld(nullptr);
  const planner::HookSampler sampler(ringWorld);
  std::unique_ptr<Reach> reach;
  if (!a.level1Only) {
    const auto w = ctx.manipWorld(nullptr);
    // The robot scene must hold the very card and ring the object model has, or level 2 would
    // plan on another puzzle.
    if (w->puzzle().geometryFingerprint(w->model()) != ringWorld->puzzle().geometryFingerprint(ringWorld->model()))
      throw InputError(t.sceneModel, "scene_model",
                       "its card and ring differ from " + t.objectModel + " (use --scene, or --level1-only)");
    reach = std::make_unique<Reach>(w);
  }
  for (size_t fi = 0; fi < chosen.size(); ++fi) {
    const auto& [name, problem] = chosen[fi];
    const fs::path dir = fs::path(a.out) / name;
    fs::create_directories(dir);
    std::mt19937_64 rng(a.seed * 1000003 + static_cast<std::uint64_t>(problem));
    int written = 0, draws = 0, unreachable = 0;
    while (written < a.count) {
      if (draws++ >= kDrawsPerInstance * a.count)
        throw InputError(t.objectModel, "", "no reachable " + name + " instance in " + std::to_string(draws - 1) + " draws");
      const auto inst = sampler.instance(problem, rng);
      if (!inst) throw InputError(t.objectModel, "", "no " + name + " instance: the geometry has no such site");
      if (reach && (!reach->graspable(inst->start) || !reach->graspable(inst->goal))) {
        ++unreachable;
        continue;
      }
      ++written;
      writeScenario(dir / (name + "-" + std::to_string(written) + ".yaml"), name, written, t, *inst, a);
    }
    std::printf("%s: %d instances in %s (%d draws out of the arms' reach)\n", name.c_str(), written, dir.string().c_str(),
                unreachable);
  }
  return 0;
}

}  // namespace

void addInstancesCommand(CLI::App& app) {
  auto a = std::make_shared<InstancesArgs>();
  CLI::App* c = app.add_subcommand("instances", "random valid problem instances as scenario files (DIR/FAMILY/FAMILY-K.yaml)");
  c->add_option("family", a->family, "takeout, changehole, flipreinsert, centerhook or all")->required();
  c->add_option("--count", a->count, "instances per family")->check(CLI::PositiveNumber);
  c->add_option("--seed", a->seed, "generator seed: same seed, same files");
  c->add_option("--out", a->out, "output folder")->required();
  c->add_option("--template", a->templ, "scenario giving scene, card pose, roadmap and limits (default scenarios/takeout.yaml)");
  c->add_option("--model", a->model, "object-only model to sample on (default: the template's)");
  c->add_option("--scene", a->scene, "robot scene (default: the template's)");
  c->add_option("--roadmap", a->roadmap, "roadmap the scenarios name (default: the template's)");
  c->add_flag("--level1-only", a->level1Only, "skip the robot-reach check (level-1 instances only)");
  c->callback([a] { runInstances(*a); });
}

}  // namespace tangle::apps
