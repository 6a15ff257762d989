#include "planner/manipulation/two_level.hpp"

#include <ompl/base/PlannerTerminationCondition.h>

#include <chrono>
#include <cstdio>
#include <optional>

#include "planner/manipulation/search.hpp"
#include "planner/manipulation/supports.hpp"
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
    return ringPath(ctx, card, o, from, ctx.scenario().ringGoal, checkPoses, ring);
  }
  bool ringPath(SolveContext& ctx, const sim::Pose* card, const SolveOptions& o, const sim::Pose& from,
                const sim::Pose& goal, bool checkPoses, RingQueryResult& ring) {
    const Scenario& s = ctx.scenario();
    const std::shared_ptr<const RingWorld> world = ctx.ringWorld(card);
    if (checkPoses) checkScenarioPoses(s, *world);
    RingPlannerParams params;
    params.resolution = s.resolution;
    RingPlanner ringPlanner(world, ctx.roadmap(), params, o.seed);
    res.report.time.setup += since(t0);
    ring = ringPlanner.query(from, goal, ptc);
    res.report.time.ringPlanning = ring.seconds;
    if (ring.solved) return true;
    fail("ring path: " + ring.failure, ptc ? FailedPhase::TimeLimit : FailedPhase::RingPlanning);
    return false;
  }

  // The level-1 path in world coordinates; the plan's start, goal and joints.
  std::vector<sim::Pose> worldPath(const std::vector<sim::Pose>& cardPath, const ManipWorld& w) {
    std::vector<sim::Pose> path;
    for (const auto& p : cardPath) path.push_back(w.cardPose() * p);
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

  // The plan's stretch on the start's support: the samples from the start whose ring is one of
  // the lift's poses; and the goal's drop.
  void markSupportContacts(const std::vector<sim::Pose>& path, const SupportSegments& seg, const RestingEnd& start,
                           const RestingEnd& goal, const ManipWorld& w) {
    plan::Plan& p = res.plan;
    auto onto = [&](const plan::Sample& smp, int from, int to) {
      for (int k = from; k <= to; ++k) {
        const sim::Pose& q = path[static_cast<size_t>(k)];
        if ((smp.ring.p - q.p).norm() < 1e-7 && sim::angleBetween(smp.ring.q, q.q) < 1e-6) return true;
      }
      return false;
    };
    const int n = static_cast<int>(p.samples.size());
    if (seg.liftEnd >= 0) {
      int to = 0;
      while (to + 1 < n && onto(p.samples[static_cast<size_t>(to + 1)], 0, seg.liftEnd)) ++to;
      p.supportContacts.push_back({"lift", start.support, 0, to, seg.liftDepth, w.cardPose() * start.settled,
                                   w.cardPose() * start.free});
    }
    if (goal.resting)
      p.supportContacts.push_back({"drop", goal.support, n - 1, n - 1, 0.0, w.cardPose() * goal.settled,
                                   w.cardPose() * goal.free});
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
SolveResult levelTwo(SolveRun& run, const Scenario& s, const ManipWorld& w, const std::vector<sim::Pose>& cardPath,
                     const SolveOptions& o, const plan::Hold& initial, const Start& start,
                     const SupportSegments& supports = {}) {
  const std::vector<sim::Pose> path = run.worldPath(cardPath, w);
  Search search(w, path, o, run.ptc, run.res.report, supports);
  SearchFailure why;
  std::optional<Track> track = start(search, why);
  if (!track) return run.fail(why.why, why.phase);
  double seconds = 0;
  const bool simplified = simplifyMotions(*track, w, run.ptc, o.threads, seconds);
  run.res.report.time.simplification += seconds;
  if (!simplified) return run.fail("time limit reached while simplifying the arm motions", FailedPhase::TimeLimit);
  return run.succeed(*track, w, s, initial);
}

nlohmann::json endJson(const RestingEnd& e, const ManipWorld& w) {
  return {{"support", e.support},
          {"given", (w.cardPose() * e.given).toArray7()},
          {"settled", (w.cardPose() * e.settled).toArray7()},
          {"settled_card_frame", e.settled.toArray7()},
          {"free", (w.cardPose() * e.free).toArray7()},
          {"drop_m", e.drop},
          {"moved_m", e.moved},
          {"turned_rad", e.turned},
          {"rest_time_s", e.restTime},
          {"speed_m_s", e.speed},
          {"depth_m", e.depth},
          {"lift_m", e.lift},
          {"touching", e.touching}};
}

// A scenario with a resting end (docs/physics.md, "Supports"): physics places the ring at each
// resting end, level 1 plans between the nearest free poses, the path gets a straight lift from
// the settled start (where the ring may touch its support, SupportSegments) and ends at the free
// pose above the settled goal, where the last release lets physics put the ring down (a
// set-down by the arm was measured: at FlipReinsert's settled goal every back-off line of the
// releasing gripper is blocked by the card).
SolveResult solveResting(const Scenario& s, const SolveOptions& o) {
  auto context = std::make_shared<SolveContext>(s);
  SolveRun run(s, o, context);
  // The scene first (the settle runs on it), saved as DIR/scene.xml right after it is compiled.
  const std::shared_ptr<const ManipWorld> w = context->manipWorld(nullptr, o.savedSceneXml);
  const std::vector<double> robot = robotStartState(*w, w->cardPose() * s.ringStart);
  RestingEnd start, goal;
  if (s.startSupport == plan::Support::Resting) start = settleRing(*w, robot, s.ringStart, s.path, "ring.start");
  if (s.goalSupport == plan::Support::Resting) goal = settleRing(*w, robot, s.ringGoal, s.path, "ring.goal");
  // Level 1 sees a support of the scene that an end rests on (the card is in its model already).
  for (const RestingEnd* e : {&start, &goal})
    if (e->support.find("table") != std::string::npos) {
      context->addObjectExtras(staticBodyXml(*w, "table"));
      break;
    }
  const std::shared_ptr<const RingWorld> rw = context->ringWorld(nullptr);
  if (start.resting) findFreePose(start, *rw, *w, robot, s.path, "ring.start");
  if (goal.resting) findFreePose(goal, *rw, *w, robot, s.path, "ring.goal");
  Scenario ends = s;
  if (start.resting) ends.ringStart = start.free;
  if (goal.resting) ends.ringGoal = goal.free;
  checkScenarioPoses(ends, *rw);
  if (goal.resting) context->setRingGoal(goal.free);
  if (start.resting) context->setRestingStart(start);
  // The settle's record, also in the report of a solve that fails from here on.
  nlohmann::json supports = nlohmann::json::object();
  if (start.resting) supports["start"] = endJson(start, *w);
  if (goal.resting) supports["goal"] = endJson(goal, *w);
  run.res.report.supports = supports;
  RingQueryResult ring;  // (the settle and the free poses count as setup: ringPath adds the time since t0)
  if (!run.ringPath(*context, nullptr, o, ends.ringStart, ends.ringGoal, false, ring)) return run.res;
  // The path: lift + level 1 + set-down, each joined at its free pose.
  std::vector<sim::Pose> path;
  SupportSegments seg;
  if (start.resting) {
    path = start.way;  // settled .. free, finer than the resolution
    path.pop_back();
    seg.liftDepth = start.depth + support_tuning::kSupportDepthSlack;
  }
  path.insert(path.end(), ring.path.begin(), ring.path.end());
  if (start.resting) seg.liftEnd = static_cast<int>(path.size() - ring.path.size());
  SolveResult r = levelTwo(run, s, *w, path, o, plan::Hold{},
                           [](Search& search, SearchFailure& why) { return search.run(why); }, seg);
  if (r.success()) {
    run.res = std::move(r);
    run.markSupportContacts(run.worldPath(path, *w), seg, start, goal, *w);
    return run.res;
  }
  return r;
}

}  // namespace

SolveResult solveTwoLevel(const Scenario& s, const SolveOptions& o) {
  if (s.startSupport == plan::Support::Resting || s.goalSupport == plan::Support::Resting) return solveResting(s, o);
  auto context = std::make_shared<SolveContext>(s);
  SolveRun run(s, o, context);
  RingQueryResult ring;
  if (!run.ringPath(*context, nullptr, o, s.ringStart, true, ring)) return run.res;
  const auto tw = Clock::now();
  const std::shared_ptr<const ManipWorld> w = context->manipWorld(nullptr, o.savedSceneXml);
  run.res.report.time.setup += since(tw);
  return levelTwo(run, s, *w, ring.path, o, plan::Hold{},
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
  const sim::Pose ringNow = w->cardPose().inverse() * w->puzzle().ringPose(st.qpos);
  // A ring still on its resting start's support (the replan came during the lift): the rest of
  // the lift, a straight line to the start's free pose under the lift's rule (level 2's follow
  // check), then level 1 from there.
  const std::optional<RestingEnd>& resting = ctx.restingStart();
  const std::shared_ptr<const RingWorld> rw = ctx.ringWorld(&card);
  const bool lifting = resting && !rw->isValid(ringNow);
  RingQueryResult ring;
  if (!run.ringPath(ctx, &card, o, lifting ? resting->free : ringNow, false, ring)) return run.res;
  if (!lifting)
    return levelTwo(run, s, *w, ring.path, o, st.hold,
                    [&st](Search& search, SearchFailure& why) { return search.resume(st, why); });
  std::vector<sim::Pose> path = straightLine(ringNow, resting->free, support_tuning::kLiftStep, rw->ringRadius());
  path.pop_back();
  SupportSegments seg;
  seg.liftDepth = resting->depth + support_tuning::kSupportDepthSlack;
  seg.liftEnd = static_cast<int>(path.size());
  path.insert(path.end(), ring.path.begin(), ring.path.end());
  SolveResult r = levelTwo(run, s, *w, path, o, st.hold,
                           [&st](Search& search, SearchFailure& why) { return search.resume(st, why); }, seg);
  if (!r.success()) return r;
  run.res = std::move(r);
  RestingEnd from = *resting;
  from.settled = ringNow;  // this plan's lift starts where the ring is now
  run.markSupportContacts(run.worldPath(path, *w), seg, from, RestingEnd{}, *w);
  if (searchDebug())
    std::fprintf(stderr, "replan from the support: %d lift steps, %zu samples, lift mark to %d\n", seg.liftEnd,
                 run.res.plan.samples.size(), run.res.plan.supportContacts.back().to);
  return run.res;
}

}  // namespace tangle::planner
