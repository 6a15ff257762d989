// `tangle solve SCENARIO.yaml [--seed N] [--strategy lazy|eager] [--time-limit S] [--threads N]
//  [--support real|fixture|START,GOAL] [--grasps paper|faces] --out DIR
//  [--execute [--grasp friction|weld] [--disturb "t=T|frac=F,target=ring|card,dx=..,dy=..,dz=.."]...
//   [--no-replan] [--replan-time-limit S]]`:
// the full two-level plan. Writes DIR/scene.xml, DIR/plan.json, DIR/report.json
// (docs/plan-format.md). Exit 1 when no plan was found (report.json says which phase and why).
// --execute then plays the plan in physics (exec/executor.hpp) with the disturbances, replanning
// from the current state when one throws the run off the plan (docs/robustness.md); writes
// DIR/execution.json (and DIR/executed_plan.json, the spliced plan, after a replan) and exits 1
// when the verdict fails.
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <filesystem>
#include <tuple>

#include "apps/commands.hpp"
#include "exec/executor.hpp"
#include "plan/json_io.hpp"
#include "plan/plan.hpp"
#include "plan/report.hpp"
#include "planner/manipulation/replan.hpp"
#include "planner/manipulation/two_level.hpp"
#include "sim/error.hpp"

namespace tangle::apps {
namespace {

struct SolveArgs {
  std::string scenario, out, strategy = "lazy";
  std::uint64_t seed = 1;
  double timeLimit = -1;
  int threads = planner::tuning::kWorkers;
  bool execute = false, noReplan = false, render = false;
  std::string size = "640x480";
  std::string grasp = "friction";
  std::string support;  // "" = the scenario's; WORD or START,GOAL
  std::string grasps;   // "" = the scenario's planning.grasps (or its supports' choice)
  std::vector<std::string> disturb;
  double replanTimeLimit = -1;  // <= 0: the scenario's time limit
};

void printPlanned(const planner::Scenario& s, const planner::SolveResult& r, const std::string& out) {
  const plan::SolveReport& rep = r.report;
  std::printf("%s: plan in %.2f s (ring %.1f ms, grasp search %.2f s, arm planning %.2f s in %d calls), %d grasp switches, "
              "%zu samples, %.1f s of motion -> %s\n",
              s.name.c_str(), rep.time.total, rep.time.ringPlanning * 1e3, rep.time.graspSearch, rep.time.armPlanning,
              rep.armPlanningCalls, rep.graspSwitches, r.plan.samples.size(), r.plan.duration(), out.c_str());
}

void printExecuted(const planner::Scenario& s, const exec::ExecutionResult& ex) {
  std::printf("%s: execution %s — final ring %.2f mm / %.4f rad from the goal, penetration %.2f mm, ring path deviation "
              "%.2f mm; %.2f s simulated in %.2f s; %zu disturbance(s), %zu replan(s)\n",
              s.name.c_str(), ex.passed ? "PASSED" : "FAILED", ex.finalPositionError * 1e3, ex.finalAngleError,
              ex.maxPenetration * 1e3, ex.ringDeviation * 1e3, ex.simTime, ex.wallTime, ex.disturbancesApplied.size(),
              ex.replans.size());
  for (const auto& da : ex.disturbancesApplied) std::printf("  disturbance: %s\n", da.text.c_str());
  for (const auto& rp : ex.replans)
    std::printf("  replan at t = %.2f s (%s): %s in %.2f s%s%s\n", rp.t, rp.reason.c_str(), rp.success ? "ok" : "FAILED",
                rp.seconds, rp.success ? "" : ": ", rp.failure.c_str());
  for (const std::string& why : ex.reasons) std::printf("  - %s\n", why.c_str());
}

// Physics playback of DIR/plan.json, with disturbances and replanning from the solve's context.
bool executePlan(const SolveArgs& a, const planner::Scenario& s, const planner::SolveResult& r,
                 const planner::SolveOptions& o, const std::vector<exec::DisturbanceSpec>& disturbances) {
  exec::ExecOptions eo;
  eo.grasp = exec::parseGraspMode(a.grasp, "command line", "--grasp");
  eo.disturbances = disturbances;
  if (!a.noReplan) {
    planner::SolveOptions ro = o;
    ro.timeLimit = a.replanTimeLimit;
    eo.replanner = planner::makeReplanner(r.context, ro);
  }
  const plan::Plan played = plan::readPlan(a.out + "/plan.json");
  const exec::ExecutionResult ex = exec::execute(played, a.out + "/scene.xml", eo, nullptr);
  plan::json_io::writeFile(a.out + "/execution.json", ex.toJson());
  if (!ex.replans.empty()) {
    plan::Plan spliced = ex.executed;
    spliced.model = "scene.xml";
    plan::writePlan(a.out + "/executed_plan.json", spliced);
  }
  printExecuted(s, ex);
  return ex.passed;
}

int run(const SolveArgs& a) {
  planner::SolveOptions o;
  o.strategy = plan::parseName<plan::Strategy>(a.strategy, "command line", "--strategy");
  std::vector<exec::DisturbanceSpec> disturbances;
  for (const std::string& d : a.disturb) disturbances.push_back(exec::parseDisturbance(d));
  if (!disturbances.empty() && !a.execute) throw InputError("command line", "--disturb", "needs --execute");
  if (a.render && !a.execute) throw InputError("command line", "--render", "needs --execute");
  exec::parseGraspMode(a.grasp, "command line", "--grasp");  // bad input before the solve, not after
  if (a.render && !disturbances.empty())
    throw InputError("command line", "--render", "filming a disturbed run is not supported yet (drop --disturb)");
  planner::Scenario s = planner::loadScenario(a.scenario);
  if (!a.support.empty()) std::tie(s.startSupport, s.goalSupport) = planner::parseSupportPair(a.support, "command line", "--support");
  if (!a.grasps.empty()) s.graspSet = plan::parseName<plan::GraspSet>(a.grasps, "command line", "--grasps");
  std::filesystem::create_directories(a.out);
  o.seed = a.seed;
  // OMPL draws every planner's RNG seed from one process-wide generator: seed it once, here,
  // before any planner exists, so the same --seed gives the same plan.
  ompl::RNG::setSeed(a.seed);
  o.timeLimit = a.timeLimit;
  o.threads = a.threads;
  o.savedSceneXml = a.out + "/scene.xml";
  const planner::SolveResult r = planner::solveTwoLevel(s, o);
  plan::writeReport(a.out + "/report.json", r.report);
  if (!r.success()) {
    std::fprintf(stderr, "tangle: %s: no plan (%s): %s\n", a.scenario.c_str(), plan::nameString(r.report.failedPhase).c_str(),
                 r.report.failure.c_str());
    return 1;
  }
  plan::writePlan(a.out + "/plan.json", r.plan);
  printPlanned(s, r, a.out);
  if (!a.execute) return 0;
  const bool passed = executePlan(a, s, r, o, disturbances);
  if (a.render) renderRunDir(a.out, a.size, 30, "");  // plays plan.json again, filming it
  return passed ? 0 : 1;
}

}  // namespace

void addSolveCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("solve", "plan the ring and the arms (two levels)");
  auto a = std::make_shared<SolveArgs>();
  cmd->add_option("scenario", a->scenario, "scenario YAML")->required();
  cmd->add_option("--seed", a->seed, "random seed (OMPL's and ours)")->check(CLI::Range(1ull, ~0ull >> 1));
  cmd->add_option("--strategy", a->strategy, "lazy (plan arms only for the chosen grasp) or eager (the paper's)");
  cmd->add_option("--time-limit", a->timeLimit, "seconds for the whole solve (default: the scenario's)")
      ->check(CLI::Validator([](std::string& v) { return std::stod(v) > 0 ? "" : "must be a positive number of seconds"; },
                             "SECONDS"));
  cmd->add_option("--threads", a->threads, "level 2's threads (default 2; the plan does not depend on it)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--support", a->support,
                  "real|fixture, or START,GOAL (e.g. real,fixture): how the ring is held when no gripper holds it, "
                  "overriding the scenario's ring.support (docs/physics.md)");
  cmd->add_option("--grasps", a->grasps,
                  "paper|faces: what a flipped grasp is, overriding planning.grasps (default: faces when an end "
                  "rests on a real support, else paper; docs/manipulation.md)");
  cmd->add_flag("--execute", a->execute, "play the plan in physics; writes DIR/execution.json, exit 1 if it fails");
  cmd->add_option("--disturb", a->disturb,
                  "with --execute: \"t=T|frac=F,target=ring|card,dx=..,dy=..,dz=..\" (world offset, m) or "
                  "\"...,target=ring,slip=S\" (m along the tube); stops at contact; repeatable");
  cmd->add_option("--grasp", a->grasp, "with --execute: friction (the fingers hold the ring by contact) or weld")
      ->capture_default_str();
  cmd->add_flag("--no-replan", a->noReplan, "with --execute: apply disturbances but do not replan");
  cmd->add_flag("--render", a->render, "with --execute: film the plan in physics (DIR/frames, DIR/video.mp4)");
  cmd->add_option("--size", a->size, "with --render: frame size WxH (default 640x480)");
  cmd->add_option("--replan-time-limit", a->replanTimeLimit, "seconds per replan (default: the scenario's time limit)")
      ->check(CLI::PositiveNumber);
  cmd->callback([a] {
    const int rc = run(*a);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tangle::apps
