#include "planner/manipulation/replan.hpp"

#include <chrono>
#include <memory>

#include "sim/error.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

namespace tangle::planner {
namespace {

// Seeds one replan tries (each a full level 1 + level 2 from the state) before it gives up.
constexpr int kReplanSeeds = 6;

sim::Holder holderFrom(const std::string& h) {
  if (h == "right") return sim::Holder::Right;
  if (h == "left") return sim::Holder::Left;
  if (h == "both") return sim::Holder::Both;
  return sim::Holder::None;
}

sim::RingSupport supportOf(Support s) { return s == Support::Fixture ? sim::RingSupport::Fixture : sim::RingSupport::Resting; }

}  // namespace

sim::Plan toPlan(const SolveResult& r, const Scenario& s, const std::string& strategy, std::uint64_t seed) {
  sim::Plan p;
  p.scenario = s.path;
  p.problem = problemName(s.problem);
  p.strategy = strategy;
  p.seed = static_cast<std::int64_t>(seed);
  p.joints = r.joints;
  p.startRing = r.startRing;
  p.goalRing = r.goalRing;
  p.startSupport = supportOf(s.startSupport);
  p.goalSupport = supportOf(s.goalSupport);
  p.graspSwitches = r.graspSwitches;
  for (const PlanSample& sm : r.samples) p.samples.push_back({sm.t, sm.q, sm.ring, holderFrom(sm.holder), sm.phase});
  for (const PlanEvent& e : r.events) {
    sim::PlanEvent pe;
    pe.t = e.t;
    pe.type = e.type == "grasp" ? sim::EventType::Grasp : sim::EventType::Release;
    pe.arm = e.arm == "left" ? sim::Arm::Left : sim::Arm::Right;
    pe.grasp = e.grasp;
    pe.graspName = e.graspName;
    p.events.push_back(pe);
  }
  return p;
}

sim::Replanner makeReplanner(const Scenario& scenario, const SolveOptions& options) {
  // Obstacles given in the card frame stay where the scenario put them in the world: only the
  // card (and its stand) move.
  Scenario base = scenario;
  sim::Pose card0 = scenario.cardPose;
  if (!scenario.hasCardPose) {
    const sim::ModelPtr m = sim::loadModel(scenario.sceneModel);
    card0 = sim::Puzzle::find(m.get(), scenario.sceneModel).cardPose(m.get());
  }
  for (Obstacle& ob : base.obstacles)
    if (ob.inCardFrame) {
      ob.pose = card0 * ob.pose;
      ob.inCardFrame = false;
    }
  SolveOptions o = options;
  o.savedSceneXml.clear();
  auto calls = std::make_shared<std::uint64_t>(0);
  return [base, o, calls](const sim::ExecState& es, std::string& failure) -> std::optional<sim::Plan> {
    Scenario s = base;
    s.cardPose = es.card;
    s.hasCardPose = true;
    ResumeState st;
    st.qpos = es.qpos;
    st.holder = sim::holderName(es.holder);
    st.primary = sim::armName(es.primary);
    st.grasp[0] = es.grasp[0];
    st.grasp[1] = es.grasp[1];
    // A level-2 dead end often belongs to the ring path, and another seed connects the ring's
    // new pose to the roadmap differently: retry with the next seeds while time is left.
    // (Seeds follow from the call count, so the same run replans the same way.)
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t call = (*calls)++;
    const double limit = o.timeLimit > 0 ? o.timeLimit : s.timeLimit;
    SolveResult r;
    for (int k = 0; k < kReplanSeeds; ++k) {
      SolveOptions ok = o;
      ok.seed = o.seed + 7919 * call + static_cast<std::uint64_t>(k);
      const double left = limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (k > 0 && left < 0.5) break;
      ok.timeLimit = left;
      r = solveFromState(s, st, ok);
      if (r.success || r.failedPhase == "input" || r.failedPhase == "time_limit" || r.failedPhase == "ring_planning")
        break;
    }
    if (!r.success) {
      failure = r.failedPhase + ": " + r.failure;
      return std::nullopt;
    }
    sim::Plan p = toPlan(r, s, o.strategy == Strategy::Lazy ? "lazy" : "eager", o.seed);
    try {
      // The contract's holding sequence starts unheld: check a copy that opens with the grasps
      // already held (at t = 0, where either side of an event is accepted).
      sim::Plan check = p;
      std::vector<sim::PlanEvent> held;
      for (int a = 0; a < 2; ++a)
        if (es.grasp[a] >= 0 && sim::holds(es.holder, a == 0 ? sim::Arm::Right : sim::Arm::Left))
          held.push_back({p.samples.front().t, sim::EventType::Grasp, a == 0 ? sim::Arm::Right : sim::Arm::Left,
                          es.grasp[a], ""});
      check.events.insert(check.events.begin(), held.begin(), held.end());
      if (es.holder == sim::Holder::Both) ++check.graspSwitches;
      sim::validatePlan(check, "replanned plan");
    } catch (const InputError& e) {
      failure = std::string("the new plan breaks the plan contract: ") + e.what();
      return std::nullopt;
    }
    return p;
  };
}

}  // namespace tangle::planner
