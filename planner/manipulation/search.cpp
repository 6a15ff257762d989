#include "planner/manipulation/search.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "planner/manipulation/parallel.hpp"
#include "planner/manipulation/tuning.hpp"

namespace tangle::planner {

namespace ob = ompl::base;
using namespace tuning;
using plan::FailedPhase;
using plan::Holder;
using plan::Phase;

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

bool searchDebug() {
  static const bool on = std::getenv("TANGLE_DEBUG") != nullptr;
  return on;
}

Search::Search(const ManipWorld& w, std::vector<sim::Pose> path, const SolveOptions& o, ob::PlannerTerminationCondition ptc,
               plan::SolveReport& stats, SupportSegments supports)
    : w_(w), path_(std::move(path)), supports_(supports), o_(o), ptc_(std::move(ptc)), st_(stats), d_(w.scratchData()) {
  for (int t = 1; t < workers(); ++t) workerData_.push_back(w.scratchData());
  for (Arm s : {Arm::Right, Arm::Left}) {
    rest_[static_cast<std::size_t>(plan::index(s))] = w.robot().keyArm("side", s);
    tucked_[static_cast<std::size_t>(plan::index(s))] = w.robot().keyArm("tucked", s);
  }
}

std::vector<double> Search::restState(const sim::Pose& ring) const {
  std::vector<double> state = w_.homeQpos();
  for (Arm s : {Arm::Right, Arm::Left}) {
    w_.robot().setArm(state, s, rest(s));
    w_.robot().setFingers(state, s, Robot::kFingerOpen);
  }
  w_.setRing(state, ring);
  return state;
}

std::optional<Track> Search::run(SearchFailure& failure) {
  const std::vector<double> state = restState(path_.front());
  if (const auto c = w_.checkFollow(state, std::nullopt, false, supports_.depthAt(0)); !c.valid) {
    failure = {"the robot's rest pose collides at the start: " + w_.describeFollow(c), FailedPhase::FirstGrasp};
    return std::nullopt;
  }
  return firstGrasp(state, failure);
}

bool Search::graspable(int k) {
  return !candidates(k, restState(path_[static_cast<size_t>(k)]), std::nullopt).empty();
}

std::optional<Track> Search::resume(const ResumeState& st, SearchFailure& failure) {
  std::vector<double> state = st.qpos;
  w_.setRing(state, path_.front());
  if (st.hold.holder == Holder::None) return firstGrasp(state, failure);
  const bool both = st.hold.holder == Holder::Both;
  const Arm arm = both ? st.hold.primary : st.hold.holder == Holder::Left ? Arm::Left : Arm::Right;
  const int gid = st.hold.graspOf(arm);
  const int grasps = static_cast<int>(w_.grasps().size());
  if (gid < 0 || gid >= grasps) {
    failure = {"the " + plan::nameString(arm) + " gripper holds the ring but its grasp id is unknown", FailedPhase::Resume};
    return std::nullopt;
  }
  // Holding fingers as the plan commands them (physics stops them on the tube, a bit wider).
  for (Arm sd : {Arm::Right, Arm::Left}) {
    const int g = st.hold.graspOf(sd);
    if ((both || sd == arm) && g >= 0 && g < grasps)
      w_.robot().setFingers(state, sd, w_.grasps()[static_cast<size_t>(g)].closedFinger);
  }
  Track t;
  t.frames.push_back({state, both ? Holder::Both : plan::holderOf(arm), both ? Phase::Handoff : Phase::Ring});
  if (both) {  // the other arm lets go and retreats, as at the end of a hand-off
    const Arm o = plan::other(arm);
    t.marks.push_back({t.frames.size(), plan::EventType::Release, o, st.hold.graspOf(o)});
    fingers(t, state, o, w_.robot().fingers(state, o), Robot::kFingerOpen, plan::holderOf(arm), Phase::Release);
    if (!retreat(t, o, t.frames.back().state, plan::holderOf(arm))) {
      failure = {lastFailure_, FailedPhase::Retreat};
      return std::nullopt;
    }
    state = t.frames.back().state;
  }
  return resumeHolding(st, arm, std::move(state), std::move(t), failure);
}

// The holder keeps the ring where it really is in the hand: its actual tool-to-ring transform.
std::optional<Track> Search::resumeHolding(const ResumeState& st, Arm arm, std::vector<double> state, Track t,
                                           SearchFailure& failure) {
  Grasp actual = w_.grasps()[static_cast<size_t>(st.hold.graspOf(arm))];
  mju_copy(d_->qpos, state.data(), w_.model()->nq);
  mj_kinematics(w_.model(), d_.get());
  actual.ringToTool = path_.front().inverse() * toolPose(d_.get(), w_.robot().arm(arm));
  w_.robot().setFingers(state, arm, actual.closedFinger);
  const int end = static_cast<int>(path_.size()) - 1;
  const FollowResult follow = followPath(w_, d_.get(), arm, actual, path_, 0, end, state, supports_);
  if (follow.last < 0) {
    failure = {"the " + plan::nameString(arm) + " gripper cannot hold the ring at its current pose: " + follow.stop,
               FailedPhase::Resume};
    return std::nullopt;
  }
  auto rest = continueFrom(0, arm, actual, state, follow, 0, true);
  if (!rest) {
    failure = searchFailure();
    return std::nullopt;
  }
  rest->dropFirstFrame();  // the first follow frame is the current state again (already in t)
  t.append(*rest);
  return t;
}

std::optional<Track> Search::firstGrasp(const std::vector<double>& state, SearchFailure& failure) {
  // First grasp: either arm, any grasp, from the rest pose; the ring sits on its fixture.
  auto cands = candidates(0, state, std::nullopt);
  if (cands.empty()) {
    // Candidate evaluation stops at the deadline, so an empty list then proves nothing.
    failure = ptc_ ? SearchFailure{"time limit reached", FailedPhase::TimeLimit}
                   : SearchFailure{"no grasp of either arm reaches the ring at its start pose", FailedPhase::FirstGrasp};
    return std::nullopt;
  }
  for (auto& c : cands) {
    if (ptc_) break;
    Track t;
    t.frames.push_back({state, Holder::None, Phase::Approach});
    if (c.handoff) {
      t.append(*c.handoff);
    } else if (!approach(t, c.arm, *c.grasp, state, c.state, Holder::None)) {
      continue;
    }
    const std::vector<double> held = t.frames.back().state;
    if (auto rest = continueFrom(0, c.arm, *c.grasp, held, c.follow, 0)) {
      t.append(*rest);
      return t;
    }
    ++st_.backtracks;
  }
  failure = searchFailure();
  return std::nullopt;
}

SearchFailure Search::searchFailure() const {
  if (ptc_) return {"time limit reached", FailedPhase::TimeLimit};
  return {lastFailure_.empty() ? "no grasp sequence carries the ring to the goal" : lastFailure_,
          lastPhase_ == FailedPhase::None ? FailedPhase::GraspSearch : lastPhase_};
}

// Holder `arm` has the ring at path[i] (its grasp configuration in `state`); `follow` is its
// hold from i. Returns the rest of the track, or nullopt at a dead end.
std::optional<Track> Search::continueFrom(int i, Arm arm, const Grasp& g, const std::vector<double>& state,
                                          const FollowResult& follow, int depth, bool handoffAtStart) {
  const int end = static_cast<int>(path_.size()) - 1;
  if (follow.last == end) {
    Track t;
    appendFollow(t, arm, i, follow, state);
    if (finalRelease(t, arm, g)) return t;
    // This grasp cannot let go of the ring at the goal (no back-off line, or the fingers would
    // open into the scene): the other arm takes it over on the way, as at any dead end.
  }
  // Hand-off points: the end of this hold, then earlier ones.
  const int stride = std::max(kSwitchBackoff, (follow.last - i) / kSwitchTries);
  std::vector<int> points;
  for (int k = follow.last; k > i && static_cast<int>(points.size()) < kSwitchTries; k -= stride) points.push_back(k);
  // (Replanning: the holder may also hand the ring off at once, where it stands.)
  if (handoffAtStart) points.push_back(i);
  for (const int k : points) {
    if (ptc_) break;
    if (auto t = tryHandoffs(i, k, arm, g, state, follow, depth)) return t;
  }
  if (lastFailure_.empty()) {
    lastFailure_ = "dead end: no hand-off found after path step " + std::to_string(follow.last) + " (" + follow.stop + ")";
    lastPhase_ = FailedPhase::Handoff;
  }
  if (!ptc_) deadEnds_.insert({i, plan::index(arm), g.id});
  return std::nullopt;
}

// The ring handed from `arm` to each candidate at path step k in turn, best first: the track
// from step i on through the first hand-off whose continuation reaches the goal.
std::optional<Track> Search::tryHandoffs(int i, int k, Arm arm, const Grasp& g, const std::vector<double>& state,
                                         const FollowResult& follow, int depth) {
  std::vector<double> atK = state;
  w_.robot().setArm(atK, arm, follow.q[static_cast<size_t>(k - i)]);
  w_.setRing(atK, path_[static_cast<size_t>(k)]);
  auto cands = candidates(k, atK, arm);
  if (searchDebug())
    std::fprintf(stderr, "[depth %d] %s holds %s from %d to %d (%s); hand-off at %d: %zu candidates, best reach %d\n",
                 depth, plan::nameString(arm).c_str(), g.name.c_str(), i, follow.last, follow.stop.c_str(), k,
                 cands.size(), cands.empty() ? -1 : cands.front().follow.last);
  for (auto& c : cands) {
    if (ptc_) return std::nullopt;
    if (c.follow.last < k + kMinProgress) break;  // sorted by reach: the rest are no better
    Track h;
    if (c.handoff) {
      h = *c.handoff;
    } else if (!handoff(h, arm, c, atK)) {
      continue;
    }
    if (deadEnds_.count({k, plan::index(c.arm), c.grasp->id})) {
      ++st_.backtracks;
      continue;
    }
    const std::vector<double> held = h.frames.back().state;
    if (auto rest = continueFrom(k, c.arm, *c.grasp, held, c.follow, depth + 1)) {
      FollowResult upToK = follow;
      upToK.last = k;
      upToK.q.resize(static_cast<size_t>(k - i + 1));
      Track t;
      appendFollow(t, arm, i, upToK, state);
      t.append(h);
      ++t.switches;
      t.append(*rest);
      return t;
    }
    ++st_.backtracks;
  }
  return std::nullopt;
}

// Grasp candidates at path[k] for the free arm(s), best (longest hold) first. `holder`: the
// arm now holding (its configuration in `state`), or none at the start.
std::vector<Search::Candidate> Search::candidates(int k, const std::vector<double>& state, std::optional<Arm> holder) {
  const auto t0 = std::chrono::steady_clock::now();
  const int end = static_cast<int>(path_.size()) - 1;
  std::vector<std::pair<Arm, const Grasp*>> jobs;
  for (Arm s : {Arm::Right, Arm::Left})
    if (!holder || s != *holder)
      for (const Grasp& g : w_.grasps()) jobs.emplace_back(s, &g);
  // Candidates are independent: evaluate them on the workers (one mjData each; the collision
  // checkers are thread-safe) and collect them in job order.
  std::vector<std::optional<Candidate>> results(jobs.size());
  forEachParallel(
      jobs.size(), workers(),
      [&](size_t j, int worker) {
        mjData* d = worker == 0 ? d_.get() : workerData_[static_cast<size_t>(worker - 1)].get();
        results[j] = evaluate(jobs[j].first, *jobs[j].second, k, end, state, holder, d);
      },
      [&] { return static_cast<bool>(ptc_); });
  std::vector<Candidate> out;
  st_.graspsEvaluated += static_cast<int>(jobs.size());
  for (auto& r : results)
    if (r) out.push_back(std::move(*r));
  st_.time.graspSearch += since(t0);
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.follow.last > b.follow.last; });
  if (out.size() > static_cast<size_t>(kCandidatesPerSwitch)) out.resize(kCandidatesPerSwitch);
  if (o_.strategy == Strategy::Eager) return planEager(std::move(out), state, holder);
  return out;
}

// The paper's order: plan the arm for every feasible candidate, then rank by hold.
std::vector<Search::Candidate> Search::planEager(std::vector<Candidate> ranked, const std::vector<double>& state,
                                                 std::optional<Arm> holder) {
  std::vector<Candidate> planned;
  for (auto& c : ranked) {
    if (ptc_) break;
    Track h;
    const bool ok = holder ? handoff(h, *holder, c, state) : approach(h, c.arm, *c.grasp, state, c.state, Holder::None);
    if (!ok) continue;
    c.handoff = std::move(h);
    planned.push_back(std::move(c));
  }
  return planned;
}

std::optional<Search::Candidate> Search::evaluate(Arm s, const Grasp& g, int k, int end, const std::vector<double>& state,
                                                  std::optional<Arm> holder, mjData* d) const {
  // IK from a few seeds (the arm is redundant: another elbow may clear what one hits).
  std::vector<double> q;
  bool found = false;
  for (const ArmQ& seed : seeds(s, state, holder)) {
    q = state;
    w_.robot().setArm(q, s, seed);
    if (!graspIk(w_, d, s, g, path_[static_cast<size_t>(k)], q)) continue;
    w_.robot().setFingers(q, s, g.closedFinger);
    // Both hold at the hand-off (or only s at the start).
    if (w_.checkFollow(q, holder ? std::optional<Arm>() : std::optional<Arm>(s), holder.has_value(),
                       supports_.depthAt(k)).valid) {
      found = true;
      break;
    }
  }
  if (!found) return std::nullopt;
  Candidate c{s, &g, q, {}, std::nullopt};
  std::vector<double> alone = q;
  if (holder) {
    w_.robot().setArm(alone, *holder, rest(*holder));
    w_.robot().setFingers(alone, *holder, Robot::kFingerOpen);
  }
  c.follow = followPath(w_, d, s, g, path_, k, end, alone, supports_);
  if (c.follow.last < k) return std::nullopt;
  return c;
}

// IK seeds for arm s: its rest pose, the holder's configuration mirrored onto s (the mirror
// rule of the fact sheet: negate pan and the three rolls), and the tucked pose.
std::vector<ArmQ> Search::seeds(Arm s, const std::vector<double>& state, std::optional<Arm> holder) const {
  std::vector<ArmQ> out{rest(s)};
  if (holder) {
    ArmQ m = w_.robot().getArm(state, *holder);
    for (int i : {0, 2, 4, 6}) m[i] = -m[i];
    for (int i = 0; i < 7; ++i) m[i] = std::clamp(m[i], w_.robot().arm(s).lower[i], w_.robot().arm(s).upper[i]);
    out.push_back(m);
  }
  out.push_back(tucked_[static_cast<std::size_t>(plan::index(s))]);
  return out;
}

}  // namespace tangle::planner
