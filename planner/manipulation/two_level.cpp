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
    res.report.graspSet = graspSetFor(s);
  }

  SolveResult fail(std::string why, FailedPhase phase) {
    res.report.failure = std::move(why);
    res.report.failedPhase = phase;
    res.report.time.total = since(t0);
    return res;
  }

  // Level 1 from `from` to the scenario's goal (card frame, the card at `card`); false and
  // the failure in the report when there is no path. The time until here counts as setup.
  bool ringPath(SolveContext& ctx, const sim::Pose* card, const SolveOptions& o, const sim::Pose& from,
                bool checkPoses, RingQueryResult& ring) {
    const std::shared_ptr<const RingWorld> world = ctx.ringWorld(card);
    if (checkPoses) checkScenarioPoses(ctx.scenario(), *world);
    res.report.time.setup += since(t0);
    return ringPathVia(ctx, card, o, {from, ctx.scenario().ringGoal}, ring);
  }

  // Level 1 through `via` (card frame, the card at `card`; at least two poses), one query per
  // leg, joined; all legs' time in the report. False and the failure in the report when a leg
  // has no path.
  bool ringPathVia(SolveContext& ctx, const sim::Pose* card, const SolveOptions& o, const std::vector<sim::Pose>& via,
                   RingQueryResult& ring) {
    RingPlannerParams params;
    params.resolution = ctx.scenario().resolution;
    RingPlanner ringPlanner(ctx.ringWorld(card), ctx.roadmap(), params, o.seed);
    for (size_t k = 0; k + 1 < via.size(); ++k) {
      RingQueryResult leg = ringPlanner.query(via[k], via[k + 1], ptc);
      res.report.time.ringPlanning += leg.seconds;
      if (!leg.solved) {
        fail("ring path: " + leg.failure, ptc ? FailedPhase::TimeLimit : FailedPhase::RingPlanning);
        return false;
      }
      if (k == 0) {
        ring = std::move(leg);
      } else {
        ring.path.insert(ring.path.end(), leg.path.begin() + 1, leg.path.end());
        ring.seconds += leg.seconds;
      }
    }
    return true;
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
          {"impact_depth_m", e.impact},
          {"lift_m", e.lift},
          {"approach_m", e.approach.empty() ? 0.0 : (e.approach.front().p - e.free.p).norm()},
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
  if (goal.resting) {
    findFreePose(goal, *rw, *w, robot, s.path, "ring.goal");
    findGoalApproach(goal, *rw, *w, robot);
  }
  Scenario ends = s;
  if (start.resting) ends.ringStart = start.free;
  if (goal.resting) ends.ringGoal = goal.approach.front();  // level 1 ends where the approach begins
  checkScenarioPoses(ends, *rw);
  if (start.resting) context->setRestingStart(start);
  nlohmann::json supports = nlohmann::json::object();
  if (start.resting) supports["start"] = endJson(start, *w);
  if (goal.resting) supports["goal"] = endJson(goal, *w);
  run.res.report.supports = supports;  // the settle's record, also in the report of a solve that fails from here on
  run.res.report.time.setup += since(run.t0);  // the settle and the free poses count as setup
  // The routes, tried in turn (report.json `supports.route`):
  // - "direct": level 1 between the free poses, then the goal's approach;
  // - "by the scenario's poses": by way of where the scenario put the resting ends before physics
  //   moved them: CenterHook's ring settles nearly flush against the card, where one grasp holds
  //   it and the direct path turns it into the card; put back where the scenario had it, the
  //   others reach it (docs/physics.md);
  // - "drop" (and the same by the start's scenario pose), only where no grasp reaches the goal's
  //   free pose (the routes ending there are then not tried): to a pose higher on the goal's
  //   approach or on its fall, let go of there (dropCandidates, landsOnGoal).
  struct Route {
    std::vector<sim::Pose> via;
    const char* name;
    std::vector<sim::Pose> approach;  // a resting goal's: level 1's end .. where the last release is
  };
  std::vector<Route> routes;
  const bool startGiven = start.resting && rw->isValid(s.ringStart);
  auto graspable = [&](const sim::Pose& inCard) {
    plan::SolveReport probe;
    Search at(*w, {w->cardPose() * inCard}, o, run.ptc, probe);
    const bool any = at.graspable(0);
    run.res.report.graspsEvaluated += probe.graspsEvaluated;
    run.res.report.time.graspSearch += probe.time.graspSearch;
    return any;
  };
  const bool freeReachable = !goal.resting || graspable(goal.free);
  if (freeReachable) {
    routes.push_back({{ends.ringStart, ends.ringGoal}, "direct", goal.approach});
    std::vector<sim::Pose> via{ends.ringStart};
    if (startGiven) via.push_back(s.ringStart);
    if (goal.resting && rw->isValid(s.ringGoal)) via.push_back(s.ringGoal);
    via.push_back(ends.ringGoal);
    if (via.size() > 2) routes.push_back({via, "by the scenario's poses", goal.approach});
  }
  std::optional<sim::Pose> dropAt;
  RestingEnd landed;
  if (!freeReachable) {
    const auto tDrop = Clock::now();
    const double probed = run.res.report.time.graspSearch;
    int tries = 0;
    for (const sim::Pose& p : dropCandidates(goal, *rw, *w, robot)) {
      if (tries >= support_tuning::kDropTries || run.ptc()) break;
      if (!graspable(p)) continue;
      ++tries;
      if (landsOnGoal(goal, p, *w, robot, landed)) {
        dropAt = p;
        break;
      }
    }
    if (searchDebug()) std::fprintf(stderr, "resting goal: no grasp reaches its free pose; drop %s\n", dropAt ? "found" : "none");
    if (dropAt) {
      // On the approach: level 1 to its far end, then straight in as far as the drop pose.
      std::vector<sim::Pose> approach{*dropAt};
      for (size_t j = 0; j + 1 < goal.approach.size(); ++j)
        if ((goal.approach[j].p - dropAt->p).norm() < 1e-12) approach.assign(goal.approach.begin(), goal.approach.begin() + j + 1);
      routes.push_back({{ends.ringStart, approach.front()}, "drop", approach});
      if (startGiven)
        routes.push_back({{ends.ringStart, s.ringStart, approach.front()}, "drop, by the start's scenario pose", approach});
      supports["goal"]["drop_from"] = (w->cardPose() * *dropAt).toArray7();
      supports["goal"]["drop_height_m"] = (w->cardPose() * *dropAt).p.z() - (w->cardPose() * goal.settled).p.z();
      supports["goal"]["drop_impact_depth_m"] = landed.impact;
      supports["goal"]["drop_lands_m"] = (landed.settled.p - goal.settled.p).norm();
      supports["goal"]["drop_lands_rad"] = sim::angleBetween(landed.settled.q, goal.settled.q);
      run.res.report.supports = supports;
    }
    // The drop's settles count as setup, its grasp probes as grasp search.
    run.res.report.time.setup += since(tDrop) - (run.res.report.time.graspSearch - probed);
  }
  if (routes.empty())
    return run.fail("no grasp of either arm reaches the ring at the resting goal's free pose, nor at a pose of its fall "
                    "from which physics lands it on the settled goal",
                    FailedPhase::GraspSearch);
  const ob::PlannerTerminationCondition whole = run.ptc;
  for (size_t k = 0;; ++k) {
    const Route& route = routes[k];
    const bool last = k + 1 == routes.size();
    RingQueryResult ring;
    if (!run.ringPathVia(*context, nullptr, o, route.via, ring)) {
      if (last || whole()) return run.res;
      run.res.report.failure.clear();
      run.res.report.failedPhase = FailedPhase::None;
      continue;
    }
    // Level 2 on a route gets a share of the time left when there is another route to try.
    const Clock::time_point now = Clock::now();
    const Clock::time_point share = now + std::chrono::duration_cast<Clock::duration>(
                                              (run.deadline - now) * support_tuning::kDirectRouteShare);
    run.ptc = last ? whole : ob::PlannerTerminationCondition([share, &whole] { return whole() || Clock::now() >= share; });
    // The path: lift + level 1 + the route's approach to the last release.
    std::vector<sim::Pose> path;
    SupportSegments seg;
    if (start.resting) {
      path = start.way;  // settled .. free, finer than the resolution
      path.pop_back();
      seg.liftDepth = start.depth + support_tuning::kSupportDepthSlack;
    }
    path.insert(path.end(), ring.path.begin(), ring.path.end());
    if (start.resting) seg.liftEnd = static_cast<int>(path.size() - ring.path.size());
    if (goal.resting) {
      path.insert(path.end(), route.approach.begin() + 1, route.approach.end());
      context->setRingGoal(route.approach.front());  // replans go where this route goes
      context->setGoalApproach(route.approach);
    }
    supports["route"] = route.name;
    run.res.report.supports = supports;
    SolveResult r = levelTwo(run, s, *w, path, o, plan::Hold{},
                             [](Search& search, SearchFailure& why) { return search.run(why); }, seg);
    run.ptc = whole;
    if (r.success()) {
      run.res = std::move(r);
      RestingEnd releasedAt = goal;
      if (goal.resting) releasedAt.free = route.approach.back();
      run.markSupportContacts(run.worldPath(path, *w), seg, start, releasedAt, *w);
      return run.res;
    }
    if (last || whole()) return r;
    if (searchDebug())
      std::fprintf(stderr, "resting ends: no plan on the route '%s' (%s); next\n", route.name, r.report.failure.c_str());
    run.res.report.failure.clear();
    run.res.report.failedPhase = FailedPhase::None;
  }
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
  // A resting goal: level 1 ends where its approach begins, the approach follows.
  const std::vector<sim::Pose>& approach = ctx.goalApproach();
  if (approach.size() > 1) ring.path.insert(ring.path.end(), approach.begin() + 1, approach.end());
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
