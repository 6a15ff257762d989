#include "planner/manipulation/two_level.hpp"

#include <ompl/base/PlannerTerminationCondition.h>

#include <chrono>
#include <cstdio>
#include <optional>

#include "planner/manipulation/search.hpp"
#include "planner/manipulation/track.hpp"
#include "planner/object/ring_planner.hpp"
#include "planner/object/ring_problem.hpp"

namespace tangle::planner {

namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;
using plan::FailedPhase;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One solve's clock, deadline and result, shared by the solve and the replan.
struct SolveRun {
  Clock::time_point t0 = Clock::now();
  Clock::time_point deadline;
  ob::PlannerTerminationCondition ptc;
  SolveResult res;

  SolveRun(const Scenario& s, const SolveOptions& o, std::shared_ptr<SolveContext> context)
      : deadline(t0 + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(o.timeLimit > 0 ? o.timeLimit : s.timeLimit))),
        ptc([d = deadline] { return Clock::now() >= d; }) {
    res.context = std::move(context);
    res.report.scenario = s.path;
    res.report.problem = problemName(s.problem);
    res.report.seed = o.seed;
    res.report.strategy = o.strategy;
  }

  SolveResult fail(std::string why, FailedPhase phase) {
    res.report.failure = std::move(why);
    res.report.failedPhase = phase;
    res.report.time.total = since(t0);
    return res;
  }

  // Level 1 from `from` to the scenario's goal (card frame, the card at `card`); false and
  // the failure in the report when there is no path.
  bool ringPath(SolveContext& ctx, const sim::Pose* card, const SolveOptions& o, const sim::Pose& from,
                bool checkPoses, RingQueryResult& ring) {
    const Scenario& s = ctx.scenario();
    const std::shared_ptr<const RingWorld> world = ctx.ringWorld(card);
    if (checkPoses) checkScenarioPoses(s, *world);
    RingPlannerParams params;
    params.resolution = s.resolution;
    RingPlanner ringPlanner(world, ctx.roadmap(), params, o.seed);
    res.report.time.setup += since(t0);
    ring = ringPlanner.query(from, s.ringGoal, ptc);
    res.report.time.ringPlanning = ring.seconds;
    if (ring.solved) return true;
    fail("ring path: " + ring.failure, ptc ? FailedPhase::TimeLimit : FailedPhase::RingPlanning);
    return false;
  }

  // The level-1 path in world coordinates; the plan's start, goal and joints.
  std::vector<sim::Pose> worldPath(const RingQueryResult& ring, const ManipWorld& w) {
    std::vector<sim::Pose> path;
    for (const auto& p : ring.path) path.push_back(w.cardPose() * p);
    res.plan.startRing = path.front();
    res.plan.goalRing = path.back();
    res.plan.joints = w.robot().planJointNames();
    return path;
  }

  SolveResult succeed(const Track& track, const ManipWorld& w, const Scenario& s, const plan::Hold& initial) {
    plan::Plan& p = res.plan;
    p.scenario = s.path;
    p.problem = problemName(s.problem);
    p.strategy = plan::nameString(res.report.strategy);
    p.seed = static_cast<std::int64_t>(res.report.seed);
    p.startSupport = s.startSupport;
    p.goalSupport = s.goalSupport;
    fillPlan(track, w, initial, p);
    p.graspSwitches = track.switches;
    res.report.graspSwitches = track.switches;
    res.report.samples = static_cast<long long>(p.samples.size());
    res.report.motionSeconds = p.duration();
    res.report.success = true;
    res.report.time.total = since(t0);
    res.report.time.recheck = recheck(track, w);
    return res;
  }

  // The seconds one more collision check of every sample takes (full scene at the follow
  // clearance, the holding grippers allowed on the ring): the plan's own check cost, which
  // total / recheck compares a solve with on any machine. Not part of `total`.
  static double recheck(const Track& track, const ManipWorld& w) {
    const auto t = Clock::now();
    int offending = 0;
    for (const Frame& f : track.frames) {
      const std::optional<plan::Arm> one = f.holder == plan::Holder::Right  ? std::optional(plan::Arm::Right)
                                           : f.holder == plan::Holder::Left ? std::optional(plan::Arm::Left)
                                                                            : std::nullopt;
      offending += !w.checkFollow(f.state, one, f.holder == plan::Holder::Both).valid;
    }
    const double seconds = since(t);
    if (searchDebug())
      std::fprintf(stderr, "recheck: %zu samples in %.3f s, %d not clear by the follow clearance (approach, grasp)\n",
                   track.frames.size(), seconds, offending);
    return seconds;
  }
};

// Level 2 on the world path from `search`'s start (run or resume), then the simplification.
template <class Start>
SolveResult levelTwo(SolveRun& run, const Scenario& s, const ManipWorld& w, const RingQueryResult& ring,
                     const SolveOptions& o, const plan::Hold& initial, const Start& start) {
  const std::vector<sim::Pose> path = run.worldPath(ring, w);
  Search search(w, path, o, run.ptc, run.res.report);
  SearchFailure why;
  std::optional<Track> track = start(search, why);
  if (!track) return run.fail(why.why, why.phase);
  double seconds = 0;
  const bool simplified = simplifyMotions(*track, w, run.ptc, o.threads, seconds);
  run.res.report.time.simplification += seconds;
  if (!simplified) return run.fail("time limit reached while simplifying the arm motions", FailedPhase::TimeLimit);
  return run.succeed(*track, w, s, initial);
}

}  // namespace

SolveResult solveTwoLevel(const Scenario& s, const SolveOptions& o) {
  auto context = std::make_shared<SolveContext>(s);
  SolveRun run(s, o, context);
  RingQueryResult ring;
  if (!run.ringPath(*context, nullptr, o, s.ringStart, true, ring)) return run.res;
  const auto tw = Clock::now();
  const std::shared_ptr<const ManipWorld> w = context->manipWorld(nullptr, o.savedSceneXml);
  run.res.report.time.setup += since(tw);
  return levelTwo(run, s, *w, ring, o, plan::Hold{},
                  [](Search& search, SearchFailure& why) { return search.run(why); });
}

SolveResult solveFromState(SolveContext& ctx, const sim::Pose& card, const ResumeState& st, const SolveOptions& o) {
  const Scenario& s = ctx.scenario();
  SolveRun run(s, o, nullptr);
  const std::shared_ptr<const ManipWorld> w = ctx.manipWorld(&card);
  if (st.qpos.size() != static_cast<size_t>(w->model()->nq))
    return run.fail("the state has " + std::to_string(st.qpos.size()) + " qpos values, the scene " +
                        std::to_string(w->model()->nq),
                    FailedPhase::Input);
  // Level 1 from the ring's current pose, in the frame of the (current) card.
  const sim::Pose ringNow = w->puzzle().ringPose(st.qpos);
  RingQueryResult ring;
  if (!run.ringPath(ctx, &card, o, w->cardPose().inverse() * ringNow, false, ring)) return run.res;
  return levelTwo(run, s, *w, ring, o, st.hold,
                  [&st](Search& search, SearchFailure& why) { return search.resume(st, why); });
}

}  // namespace tangle::planner
