#include "planner/manipulation/replan.hpp"

#include <chrono>

#include "sim/error.hpp"

namespace tangle::planner {
namespace {

// Seeds one replan tries (each a full level 1 + level 2 from the state) before it gives up.
constexpr int kReplanSeeds = 6;

// Failures another seed cannot mend.
bool noOtherSeedHelps(plan::FailedPhase p) {
  return p == plan::FailedPhase::Input || p == plan::FailedPhase::TimeLimit || p == plan::FailedPhase::RingPlanning;
}

}  // namespace

exec::Replanner makeReplanner(std::shared_ptr<SolveContext> context, const SolveOptions& options) {
  SolveOptions o = options;
  o.savedSceneXml.clear();
  auto calls = std::make_shared<std::uint64_t>(0);
  return [context, o, calls](const exec::ExecState& es, std::string& failure) -> std::optional<plan::Plan> {
    const ResumeState st{es.qpos, es.hold};
    // A level-2 dead end often belongs to the ring path, and another seed connects the ring's
    // new pose to the roadmap differently: retry with the next seeds while time is left.
    // (Seeds follow from the call count, so the same run replans the same way.)
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t call = (*calls)++;
    const double limit = o.timeLimit > 0 ? o.timeLimit : context->scenario().timeLimit;
    SolveResult r;
    for (int k = 0; k < kReplanSeeds; ++k) {
      SolveOptions ok = o;
      ok.seed = o.seed + 7919 * call + static_cast<std::uint64_t>(k);
      const double left = limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (k > 0 && left < 0.5) break;
      ok.timeLimit = left;
      r = solveFromState(*context, es.card, st, ok);
      if (r.success() || noOtherSeedHelps(r.report.failedPhase)) break;
    }
    if (!r.success()) {
      failure = plan::nameString(r.report.failedPhase) + ": " + r.report.failure;
      return std::nullopt;
    }
    try {
      plan::CheckOptions check;
      check.initial = es.hold;
      plan::validatePlan(r.plan, "replanned plan", check);
    } catch (const InputError& e) {
      failure = std::string("the new plan breaks the plan contract: ") + e.what();
      return std::nullopt;
    }
    return std::move(r.plan);
  };
}

}  // namespace tangle::planner
