#include "planner/manipulation/two_level.hpp"

#include <ompl/base/PlannerTerminationCondition.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>
#include <tuple>
#include <thread>

#include "planner/arm/arm_planner.hpp"
#include "planner/grasp/follower.hpp"
#include "planner/manipulation/manip_world.hpp"
#include "planner/object/ring_problem.hpp"
#include "sim/error.hpp"

namespace tangle::planner {

namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;

namespace {

// Tuning constants of level 2 (docs/manipulation.md).
constexpr double kPreGraspDistance = 0.05;  // approach / back-off: at least this far (m) ...
constexpr double kLineMaxDistance = 0.12;   // ... and on until clear for a free motion
// Directions tried for approach / back-off lines, in the tool frame (x = approach axis); all
// stay in the plane of the tube (tool x-z), so the open fingers never sweep into it.
const Eigen::Vector3d kLineDirections[] = {{-1, 0, 0}, {-0.7071, 0, 0.7071}, {-0.7071, 0, -0.7071}, {0, 0, 1}, {0, 0, -1}};
constexpr double kFingerStep = 0.02;        // finger joint change per sample (rad)
constexpr int kSwitchBackoff = 20;          // least path steps between hand-off points tried
constexpr int kSwitchTries = 6;             // hand-off points tried (spread over the hold) before a dead end
constexpr int kMinProgress = 15;            // a new grasp must carry the ring at least this far
constexpr int kCandidatesPerSwitch = 6;     // best candidates tried (then backtrack)
constexpr double kJointSpeed = 0.6;         // rad/s, for the plan's time stamps
constexpr double kRingSpeed = 0.04;         // m/s
constexpr double kMinDt = 0.004;            // s
constexpr int kWorkers = 2;                 // threads for grasp-candidate evaluation (2-core machines)

// TANGLE_DEBUG=1 prints the grasp search as it goes (stderr).
bool debugOn() {
  static const bool on = std::getenv("TANGLE_DEBUG") != nullptr;
  return on;
}
#define TANGLE_DEBUG_LOG(...)                 \
  do {                                        \
    if (debugOn()) std::fprintf(stderr, __VA_ARGS__); \
  } while (0)

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

enum Holder { kNone = 0, kRight = 1, kLeft = 2, kBoth = 3 };
Holder holderOf(Side s) { return s == Side::Right ? kRight : kLeft; }
const char* holderName(int h) { return h == kNone ? "none" : h == kRight ? "right" : h == kLeft ? "left" : "both"; }

struct Frame {
  std::vector<double> state;  // full qpos
  int holder;
  const char* phase;
};

struct Mark {
  size_t frame;  // event happens at this frame
  bool grasp;
  Side arm;
  int graspId;
};

// A free arm motion inside a track: frames [first, first + count) interpolate `waypoints`
// for arm `side`, everything else as in `base`. Kept so that only the motions of the final
// track are simplified (the search discards many).
struct Motion {
  size_t first, count;
  Side side;
  std::vector<ArmQ> waypoints;
  std::vector<double> base;
  int holder;
  const char* phase;
  std::uint64_t seed;  // of its plan, reused for its simplification
};

struct Track {
  std::vector<Frame> frames;
  std::vector<Mark> marks;
  std::vector<Motion> motions;
  int switches = 0;
};

struct Candidate {
  Side arm;
  const Grasp* grasp;
  std::vector<double> state;  // at the switch index, both arms at their grasp configurations
  FollowResult follow;        // from the switch index, other arm at rest
  std::optional<Track> handoff;  // eager: motions planned before ranking
};

class Search {
 public:
  Search(const ManipWorld& w, std::vector<sim::Pose> path, const SolveOptions& o, ob::PlannerTerminationCondition ptc,
         SolveResult& stats)
      : w_(w), path_(std::move(path)), o_(o), ptc_(std::move(ptc)), st_(stats), d_(w.scratchData()) {
    for (int t = 1; t < kWorkers; ++t) workerData_.push_back(w.scratchData());
    for (Side s : {Side::Right, Side::Left}) {
      rest_[static_cast<int>(s)] = w.robot().keyArm("side", s);
      tucked_[static_cast<int>(s)] = w.robot().keyArm("tucked", s);
    }
  }

  // Track from the ring on its fixture at path[0] to the goal, or nullopt.
  std::optional<Track> run(std::string& failure, std::string& phase) {
    std::vector<double> state = w_.homeQpos();
    for (Side s : {Side::Right, Side::Left}) {
      w_.robot().setArm(state, s, rest(s));
      w_.robot().setFingers(state, s, Robot::kFingerOpen);
    }
    w_.setRing(state, path_.front());
    if (const auto c = w_.checkFollow(state, std::nullopt); !c.valid) {
      failure = "the robot's rest pose collides at the start: " + w_.describeFollow(c);
      phase = "first_grasp";
      return std::nullopt;
    }
    return firstGrasp(state, failure, phase);
  }

  // Replanning: the track from `st` (the ring at path[0]) to the goal, or nullopt.
  std::optional<Track> resume(const ResumeState& st, std::string& failure, std::string& phase) {
    std::vector<double> state = st.qpos;
    w_.setRing(state, path_.front());
    if (st.holder == "none") return firstGrasp(state, failure, phase);
    const bool both = st.holder == "both";
    const Side arm = (both ? st.primary : st.holder) == "left" ? Side::Left : Side::Right;
    const int gid = st.grasp[static_cast<int>(arm)];
    if (gid < 0 || gid >= static_cast<int>(w_.grasps().size())) {
      failure = std::string("the ") + sideName(arm) + " gripper holds the ring but its grasp id is unknown";
      phase = "resume";
      return std::nullopt;
    }
    // Holding fingers as the plan commands them (physics stops them on the tube, a bit wider).
    for (Side sd : {Side::Right, Side::Left}) {
      const int g = st.grasp[static_cast<int>(sd)];
      if ((both || sd == arm) && g >= 0 && g < static_cast<int>(w_.grasps().size()))
        w_.robot().setFingers(state, sd, w_.grasps()[static_cast<size_t>(g)].closedFinger);
    }
    Track t;
    t.frames.push_back({state, both ? kBoth : holderOf(arm), both ? "handoff" : "ring"});
    if (both) {  // the other arm lets go and retreats, as at the end of a hand-off
      const Side o = other(arm);
      t.marks.push_back({t.frames.size(), false, o, st.grasp[static_cast<int>(o)]});
      fingers(t, state, o, w_.robot().fingers(state, o), Robot::kFingerOpen, holderOf(arm), "release");
      if (!retreat(t, o, t.frames.back().state, holderOf(arm))) {
        failure = lastFailure_;
        phase = "retreat";
        return std::nullopt;
      }
      state = t.frames.back().state;
    }
    // The holder keeps the ring where it really is in the hand: its actual tool-to-ring transform.
    Grasp actual = w_.grasps()[static_cast<size_t>(gid)];
    mju_copy(d_->qpos, state.data(), w_.model()->nq);
    mj_kinematics(w_.model(), d_.get());
    actual.ringToTool = path_.front().inverse() * toolPose(d_.get(), w_.robot().arm(arm));
    w_.robot().setFingers(state, arm, actual.closedFinger);
    const int end = static_cast<int>(path_.size()) - 1;
    const FollowResult follow = followPath(w_, d_.get(), arm, actual, path_, 0, end, state);
    if (follow.last < 0) {
      failure = "the " + std::string(sideName(arm)) + " gripper cannot hold the ring at its current pose: " + follow.stop;
      phase = "resume";
      return std::nullopt;
    }
    // The first follow frame is the current state again (already in t).
    Track rest;
    if (auto r = continueFrom(0, arm, actual, state, follow, 0, true)) {
      rest = std::move(*r);
    } else {
      failure = ptc_ ? "time limit reached" : lastFailure_.empty() ? "no grasp sequence carries the ring to the goal" : lastFailure_;
      phase = ptc_ ? "time_limit" : lastPhase_.empty() ? "grasp_search" : lastPhase_;
      return std::nullopt;
    }
    if (!rest.frames.empty()) {
      rest.frames.erase(rest.frames.begin());
      for (Mark& m : rest.marks) m.frame = m.frame > 0 ? m.frame - 1 : 0;
      for (Motion& mo : rest.motions) mo.first = mo.first > 0 ? mo.first - 1 : 0;
    }
    append(t, rest);
    return t;
  }


  // Shortens the free arm motions of the final track (OMPL reduceVertices + shortcutPath in the
  // scene each was planned in, each from its own seed, so on kWorkers threads at once), then
  // splices them in last first so earlier frame indices stay put. At the deadline the
  // remaining ones keep RRTConnect's path.
  void simplifyMotions(Track& t) {
    const auto t0 = Clock::now();
    std::vector<std::optional<ArmPlan>> simplified(t.motions.size());
    auto work = [&](size_t first) {
      for (size_t j = first; j < t.motions.size() && !ptc_; j += kWorkers) {
        const Motion& mo = t.motions[j];
        simplified[j] = simplifyArmMotion(w_, mo.side, mo.base, mo.waypoints, mo.seed);
      }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < kWorkers; ++k) pool.emplace_back(work, static_cast<size_t>(k));
    work(0);
    for (auto& th : pool) th.join();
    st_.tSimplify += since(t0);
    for (size_t j = t.motions.size(); j-- > 0;) {
      if (!simplified[j]) continue;
      const Motion& mo = t.motions[j];
      const ArmPlan& sp = *simplified[j];
      std::vector<Frame> fresh;
      fresh.reserve(sp.path.size());
      for (const ArmQ& q : sp.path) {
        std::vector<double> st = mo.base;
        w_.robot().setArm(st, mo.side, q);
        fresh.push_back({std::move(st), mo.holder, mo.phase});
      }
      const auto at = t.frames.begin() + static_cast<std::ptrdiff_t>(mo.first);
      t.frames.erase(at, at + static_cast<std::ptrdiff_t>(mo.count));
      t.frames.insert(t.frames.begin() + static_cast<std::ptrdiff_t>(mo.first), fresh.begin(), fresh.end());
      const std::ptrdiff_t delta = static_cast<std::ptrdiff_t>(fresh.size()) - static_cast<std::ptrdiff_t>(mo.count);
      for (Mark& m : t.marks)
        if (m.frame >= mo.first + mo.count) m.frame = static_cast<size_t>(static_cast<std::ptrdiff_t>(m.frame) + delta);
    }
    t.motions.clear();
  }

 private:
  std::optional<Track> firstGrasp(const std::vector<double>& state, std::string& failure, std::string& phase) {
    // First grasp: either arm, any grasp, from the rest pose; the ring sits on its fixture.
    auto cands = candidates(0, state, std::nullopt);
    if (cands.empty()) {
      // Candidate evaluation stops at the deadline, so an empty list then proves nothing.
      failure = ptc_ ? "time limit reached" : "no grasp of either arm reaches the ring at its start pose";
      phase = ptc_ ? "time_limit" : "first_grasp";
      return std::nullopt;
    }
    for (auto& c : cands) {
      if (ptc_) break;
      Track t;
      t.frames.push_back({state, kNone, "approach"});
      if (c.handoff) {
        append(t, *c.handoff);
      } else if (!approach(t, c.arm, *c.grasp, state, c.state, kNone)) {
        continue;
      }
      std::vector<double> held = t.frames.back().state;
      if (auto rest = continueFrom(0, c.arm, *c.grasp, held, c.follow, 0)) {
        append(t, *rest);
        return t;
      }
      ++st_.backtracks;
    }
    failure = ptc_ ? "time limit reached" : lastFailure_.empty() ? "no grasp sequence carries the ring to the goal" : lastFailure_;
    phase = ptc_ ? "time_limit" : lastPhase_.empty() ? "grasp_search" : lastPhase_;
    return std::nullopt;
  }

  const ArmQ& rest(Side s) const { return rest_[static_cast<int>(s)]; }

  // IK seeds for arm s: its rest pose, the holder's configuration mirrored onto s (the mirror
  // rule of the fact sheet: negate pan and the three rolls), and the tucked pose.
  std::vector<ArmQ> seeds(Side s, const std::vector<double>& state, std::optional<Side> holder) const {
    std::vector<ArmQ> out{rest(s)};
    if (holder) {
      ArmQ m = w_.robot().getArm(state, *holder);
      for (int i : {0, 2, 4, 6}) m[i] = -m[i];
      for (int i = 0; i < 7; ++i) m[i] = std::clamp(m[i], w_.robot().arm(s).lower[i], w_.robot().arm(s).upper[i]);
      out.push_back(m);
    }
    out.push_back(tucked_[static_cast<int>(s)]);
    return out;
  }

  static void append(Track& a, const Track& b) {
    const size_t off = a.frames.size();
    a.frames.insert(a.frames.end(), b.frames.begin(), b.frames.end());
    for (Mark m : b.marks) {
      m.frame += off;
      a.marks.push_back(m);
    }
    for (Motion mo : b.motions) {
      mo.first += off;
      a.motions.push_back(std::move(mo));
    }
    a.switches += b.switches;
  }

  // Holder `arm` has the ring at path[i] (its grasp configuration in `state`); `follow` is its
  // hold from i. Returns the rest of the track, or nullopt at a dead end.
  std::optional<Track> continueFrom(int i, Side arm, const Grasp& g, const std::vector<double>& state,
                                    const FollowResult& follow, int depth, bool handoffAtStart = false) {
    const int end = static_cast<int>(path_.size()) - 1;
    Track t;
    if (follow.last == end) {
      appendFollow(t, arm, i, follow, state);
      if (!finalRelease(t, arm, g)) return std::nullopt;
      return t;
    }
    // Hand-off points: the end of this hold, then earlier ones.
    const int stride = std::max(kSwitchBackoff, (follow.last - i) / kSwitchTries);
    std::vector<int> points;
    for (int k = follow.last; k > i && static_cast<int>(points.size()) < kSwitchTries; k -= stride) points.push_back(k);
    // (Replanning: the holder may also hand the ring off at once, where it stands.)
    if (handoffAtStart) points.push_back(i);
    for (const int k : points) {
      if (ptc_) break;
      std::vector<double> atK = state;
      w_.robot().setArm(atK, arm, follow.q[k - i]);
      w_.setRing(atK, path_[k]);
      auto cands = candidates(k, atK, arm);
      TANGLE_DEBUG_LOG("[depth %d] %s holds %s from %d to %d (%s); hand-off at %d: %zu candidates, best reach %d\n", depth,
                       sideName(arm), g.name.c_str(), i, follow.last, follow.stop.c_str(), k, cands.size(),
                       cands.empty() ? -1 : cands.front().follow.last);
      for (auto& c : cands) {
        if (ptc_) return std::nullopt;
        if (c.follow.last < k + kMinProgress) break;  // sorted by reach: the rest are no better
        Track h;
        if (c.handoff) {
          h = *c.handoff;
        } else if (!handoff(h, arm, c, atK)) {
          continue;
        }
        if (deadEnds_.count({k, static_cast<int>(c.arm), c.grasp->id})) {
          ++st_.backtracks;
          continue;
        }
        const std::vector<double> held = h.frames.back().state;
        if (auto rest = continueFrom(k, c.arm, *c.grasp, held, c.follow, depth + 1)) {
          FollowResult upToK = follow;
          upToK.last = k;
          upToK.q.resize(static_cast<size_t>(k - i + 1));
          appendFollow(t, arm, i, upToK, state);
          append(t, h);
          ++t.switches;
          append(t, *rest);
          return t;
        }
        ++st_.backtracks;
      }
    }
    if (lastFailure_.empty()) {
      lastFailure_ = "dead end: no hand-off found after path step " + std::to_string(follow.last) + " (" + follow.stop + ")";
      lastPhase_ = "handoff";
    }
    if (!ptc_) deadEnds_.insert({i, static_cast<int>(arm), g.id});
    return std::nullopt;
  }

  // Grasp candidates at path[k] for the free arm(s), best (longest hold) first. `holder`: the
  // arm now holding (its configuration in `state`), or none at the start.
  std::vector<Candidate> candidates(int k, const std::vector<double>& state, std::optional<Side> holder) {
    const auto t0 = Clock::now();
    const int end = static_cast<int>(path_.size()) - 1;
    std::vector<std::pair<Side, const Grasp*>> jobs;
    for (Side s : {Side::Right, Side::Left})
      if (!holder || s != *holder)
        for (const Grasp& g : w_.grasps()) jobs.emplace_back(s, &g);
    // Candidates are independent: evaluate them on kWorkers threads (one mjData each; the
    // collision checkers are thread-safe) and collect them in job order, so the result does not
    // depend on the thread count.
    std::vector<std::optional<Candidate>> results(jobs.size());
    auto work = [&](size_t first, mjData* d) {
      for (size_t j = first; j < jobs.size(); j += kWorkers) {
        if (ptc_) return;
        results[j] = evaluate(jobs[j].first, *jobs[j].second, k, end, state, holder, d);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < kWorkers; ++t) pool.emplace_back(work, static_cast<size_t>(t), workerData_[t - 1].get());
    work(0, d_.get());
    for (auto& th : pool) th.join();
    std::vector<Candidate> out;
    st_.graspsEvaluated += static_cast<int>(jobs.size());
    for (auto& r : results)
      if (r) out.push_back(std::move(*r));
    st_.tGraspSearch += since(t0);
    std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.follow.last > b.follow.last; });
    if (out.size() > static_cast<size_t>(kCandidatesPerSwitch)) out.resize(kCandidatesPerSwitch);
    if (o_.strategy == Strategy::Eager) {
      // The paper's order: plan the arm for every feasible candidate, then rank by hold.
      std::vector<Candidate> planned;
      for (auto& c : out) {
        if (ptc_) break;
        Track h;
        bool ok = holder ? handoff(h, *holder, c, state) : approach(h, c.arm, *c.grasp, state, c.state, kNone);
        if (!ok) continue;
        c.handoff = std::move(h);
        planned.push_back(std::move(c));
      }
      return planned;
    }
    return out;
  }

  std::optional<Candidate> evaluate(Side s, const Grasp& g, int k, int end, const std::vector<double>& state,
                                    std::optional<Side> holder, mjData* d) const {
    // IK from a few seeds (the arm is redundant: another elbow may clear what one hits).
    std::vector<double> q;
    bool found = false;
    for (const ArmQ& seed : seeds(s, state, holder)) {
      q = state;
      w_.robot().setArm(q, s, seed);
      if (!graspIk(w_, d, s, g, path_[k], q)) continue;
      w_.robot().setFingers(q, s, g.closedFinger);
      // Both hold at the hand-off (or only s at the start).
      if (w_.checkFollow(q, holder ? std::optional<Side>() : std::optional<Side>(s), holder.has_value()).valid) {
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
    c.follow = followPath(w_, d, s, g, path_, k, end, alone);
    if (c.follow.last < k) return std::nullopt;
    return c;
  }

  // Free arm `s` from its configuration in `from` to the grasp configuration in `graspState`:
  // plan to the pre-grasp, approach along the tool axis, close. The ring is held by `holder`.
  bool approach(Track& t, Side s, const Grasp& g, const std::vector<double>& from, const std::vector<double>& graspState,
                int holder) {
    const std::vector<ArmQ> line = approachLine(s, graspState);
    if (line.empty()) return fail(kNoApproachLine, "handoff");
    return approachAlong(t, s, g, from, line, holder);
  }

  static constexpr const char* kNoApproachLine = "every approach line to the grasp is blocked or out of reach";
  static constexpr const char* kNoBackOffLine = "every back-off line from the grasp is blocked";

  // The approach line is a back-off line from the grasp (fingers open), reversed: it ends exactly there.
  std::vector<ArmQ> approachLine(Side s, const std::vector<double>& graspState) {
    std::vector<double> open = graspState;
    w_.robot().setFingers(open, s, Robot::kFingerOpen);
    std::vector<ArmQ> line = backOff(s, open, d_.get());
    std::reverse(line.begin(), line.end());
    return line;
  }

  bool approachAlong(Track& t, Side s, const Grasp& g, const std::vector<double>& from, const std::vector<ArmQ>& line,
                     int holder) {
    // A free hand is open, except after a replan that caught it half open (mid-release, maybe
    // close to the card): then it moves as it is and opens at the pre-grasp, clear of the card.
    const double f0 = w_.robot().fingers(from, s);
    const bool openAtStart = std::abs(f0 - Robot::kFingerOpen) < 1e-6;
    std::vector<double> moving = from;
    if (openAtStart) w_.robot().setFingers(moving, s, Robot::kFingerOpen);
    ++st_.armPlanningCalls;
    const std::uint64_t seed = nextArmSeed();
    const ArmPlan p = planArmMotion(w_, s, moving, w_.robot().getArm(moving, s), line.front(), ptc_, seed);
    st_.tArmPlanning += p.planSeconds;
    if (!p.ok) return fail("arm planning to the pre-grasp failed: " + p.why, "handoff");
    if (openAtStart) fingers(t, moving, s, f0, Robot::kFingerOpen, holder, "approach");
    t.motions.push_back({t.frames.size(), p.path.size(), s, p.waypoints, moving, holder, "approach", seed});
    for (const ArmQ& q : p.path) push(t, moving, s, q, holder, "approach");
    if (!openAtStart) fingers(t, moving, s, f0, Robot::kFingerOpen, holder, "approach");
    for (const ArmQ& q : line) push(t, moving, s, q, holder, "approach");
    const int closedHolder = holder == kNone ? holderOf(s) : kBoth;
    fingers(t, moving, s, Robot::kFingerOpen, g.closedFinger, holder, "grasp");
    t.frames.back().holder = closedHolder;
    t.marks.push_back({t.frames.size() - 1, true, s, g.id});
    return true;
  }

  // Ring held by `holder` at the switch; candidate c's arm takes it; the holder lets go and
  // retreats. Both straight lines are found first (cheap, and the usual reason a candidate
  // fails); then the two free motions are planned at once, the holder's retreat on the worker
  // thread: it starts where both grasp and the holder's fingers are open, known in advance.
  bool handoff(Track& t, Side holder, const Candidate& c, const std::vector<double>& atK) {
    const std::vector<ArmQ> line = approachLine(c.arm, c.state);
    if (line.empty()) return fail(kNoApproachLine, "handoff");
    std::vector<double> released = c.state;
    w_.robot().setFingers(released, holder, Robot::kFingerOpen);
    const std::vector<ArmQ> back = backOff(holder, released, d_.get());
    if (back.empty()) return fail(kNoBackOffLine, "retreat");
    const std::uint64_t retreatSeed = nextArmSeed();
    std::atomic<bool> cancel{false};
    const ob::PlannerTerminationCondition retreatPtc([&] { return cancel.load() || ptc_(); });
    ArmPlan away;
    std::thread worker([&] { away = planRetreat(holder, released, back, retreatPtc, retreatSeed); });
    // The candidate arm is still where it was (at rest, open, except right after a replan).
    const bool reached = approachAlong(t, c.arm, *c.grasp, atK, line, holderOf(holder));
    if (!reached) cancel = true;
    const auto waitStart = Clock::now();
    worker.join();
    st_.tArmPlanning += since(waitStart);  // the part of the retreat's planning the approach did not hide
    ++st_.armPlanningCalls;
    if (!reached) return false;
    // The old holder opens, backs off along its tool axis and goes to its rest pose.
    t.marks.push_back({t.frames.size(), false, holder, -1});  // the first opening frame
    std::vector<double> both = t.frames.back().state;
    fingers(t, both, holder, w_.robot().fingers(both, holder), Robot::kFingerOpen, holderOf(c.arm), "release");
    return appendRetreat(t, holder, released, holderOf(c.arm), back, away, retreatSeed);
  }

  // A straight tool line away from the grasp: along -approach first, then tilted toward the tube.
  std::vector<ArmQ> backOff(Side s, const std::vector<double>& state, mjData* d) const {
    for (const auto& dir : kLineDirections) {
      auto line = toolLine(w_, d, s, state, dir, kPreGraspDistance, kLineMaxDistance, false);
      if (!line.empty()) return line;
    }
    return {};
  }

  // Arm s, at the end of back-off line `back` from `state`, to its rest pose. Reads only its
  // arguments and the world, so it may run beside the search.
  ArmPlan planRetreat(Side s, const std::vector<double>& state, const std::vector<ArmQ>& back,
                      const ob::PlannerTerminationCondition& ptc, std::uint64_t seed) const {
    std::vector<double> from = state;
    w_.robot().setArm(from, s, back.back());
    return planArmMotion(w_, s, from, back.back(), rest(s), ptc, seed);
  }

  bool appendRetreat(Track& t, Side s, std::vector<double> state, int holder, const std::vector<ArmQ>& back,
                     const ArmPlan& p, std::uint64_t seed) {
    if (!p.ok) return fail("arm planning to the rest pose failed: " + p.why, "retreat");
    for (const ArmQ& q : back) push(t, state, s, q, holder, "retreat");
    const char* phase = holder == kNone ? "rest" : "retreat";
    t.motions.push_back({t.frames.size(), p.path.size(), s, p.waypoints, state, holder, phase, seed});
    for (const ArmQ& q : p.path) push(t, state, s, q, holder, phase);
    return true;
  }

  bool retreat(Track& t, Side s, const std::vector<double>& state, int holder) {
    const std::vector<ArmQ> back = backOff(s, state, d_.get());
    if (back.empty()) return fail(kNoBackOffLine, "retreat");
    const std::uint64_t seed = nextArmSeed();
    ++st_.armPlanningCalls;
    const ArmPlan p = planRetreat(s, state, back, ptc_, seed);
    st_.tArmPlanning += p.planSeconds;
    return appendRetreat(t, s, state, holder, back, p, seed);
  }

  bool finalRelease(Track& t, Side s, const Grasp& g) {
    std::vector<double> state = t.frames.back().state;
    t.marks.push_back({t.frames.size(), false, s, g.id});  // the first opening frame
    fingers(t, state, s, g.closedFinger, Robot::kFingerOpen, kNone, "release");
    if (!retreat(t, s, t.frames.back().state, kNone)) {
      lastPhase_ = "final_release";
      return false;
    }
    return true;
  }

  void appendFollow(Track& t, Side arm, int i, const FollowResult& f, std::vector<double> state) {
    for (int k = i; k <= f.last; ++k) {
      w_.robot().setArm(state, arm, f.q[k - i]);
      w_.setRing(state, path_[k]);
      t.frames.push_back({state, holderOf(arm), "ring"});
    }
  }

  static int fingerSteps(double a, double b) { return std::max(1, static_cast<int>(std::ceil(std::abs(b - a) / kFingerStep))); }

  void fingers(Track& t, std::vector<double>& state, Side s, double from, double to, int holder, const char* phase) {
    const int n = fingerSteps(from, to);
    for (int k = 1; k <= n; ++k) {
      w_.robot().setFingers(state, s, k == n ? to : from + (to - from) * k / n);
      t.frames.push_back({state, holder, phase});
    }
  }

  void push(Track& t, std::vector<double>& state, Side s, const ArmQ& q, int holder, const char* phase) {
    w_.robot().setArm(state, s, q);
    t.frames.push_back({state, holder, phase});
  }


  // The seed of the next arm plan: the solve's seed and the plan's place in the search's
  // (single-threaded, deterministic) order, mixed (splitmix64) so nearby seeds draw unrelated streams.
  std::uint64_t nextArmSeed() {
    std::uint64_t z = o_.seed * 0x9E3779B97F4A7C15ull + ++armPlans_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  bool fail(std::string why, const char* phase) {
    TANGLE_DEBUG_LOG("    fail (%s): %s\n", phase, why.c_str());
    lastFailure_ = std::move(why);
    lastPhase_ = phase;
    return false;
  }

  const ManipWorld& w_;
  std::vector<sim::Pose> path_;
  const SolveOptions& o_;
  ob::PlannerTerminationCondition ptc_;
  SolveResult& st_;
  sim::DataPtr d_;
  std::vector<sim::DataPtr> workerData_;
  std::array<ArmQ, 2> rest_{}, tucked_{};
  std::string lastFailure_, lastPhase_;
  // (path step, arm, grasp id) from which continuing was searched in full and failed. The rest
  // of the search depends on these almost alone (the released arm is back at rest), so a dead
  // end is not searched again from another branch: without this, backtracking re-explores the
  // same failing subtrees and CenterHook replans ran into their time limit.
  std::set<std::tuple<int, int, int>> deadEnds_;
  std::uint64_t armPlans_ = 0;
};

}  // namespace

// Frames -> the result's samples and events (t from 0). `initialGrasp` (right, left): grasps held
// when the track begins (replanning), or null.
static void toResult(const Track& track, const ManipWorld& w, SolveResult& res, const int* initialGrasp) {
  // Frames -> samples with time stamps; marks -> events. Continuous joints are unwrapped: the
  // search may reach a pose as q + 2 pi k, the same configuration, but the output must not jump.
  const std::vector<int> adr = w.robot().planQposAdr();
  std::vector<bool> continuous(adr.size(), false);
  for (Side sd : {Side::Right, Side::Left})
    for (int k = 0; k < 7; ++k)
      if (w.robot().arm(sd).continuous[k])
        for (size_t j = 0; j < adr.size(); ++j)
          if (adr[j] == w.robot().arm(sd).qposAdr[k]) continuous[j] = true;
  const double radius = w.puzzle().ring.centreRadius + w.puzzle().ring.tubeRadius;
  double t = 0;
  std::vector<double> prev;
  sim::Pose prevRing;
  for (size_t i = 0; i < track.frames.size(); ++i) {
    const Frame& f = track.frames[i];
    PlanSample sm;
    for (int a : adr) sm.q.push_back(f.state[a]);
    if (i > 0)
      for (size_t k = 0; k < sm.q.size(); ++k)
        if (continuous[k]) sm.q[k] = prev[k] + std::remainder(sm.q[k] - prev[k], 2 * M_PI);
    sm.ring = w.puzzle().ringPose(f.state);
    if (i > 0) {
      double dq = 0;
      for (size_t k = 0; k < sm.q.size(); ++k) dq = std::max(dq, std::abs(sm.q[k] - prev[k]));
      const double dr = (sm.ring.p - prevRing.p).norm() + radius * sim::angleBetween(sm.ring.q, prevRing.q);
      t += std::max({dq / kJointSpeed, dr / kRingSpeed, kMinDt});
    }
    sm.t = t;
    sm.holder = holderName(f.holder);
    sm.phase = f.phase;
    prev = sm.q;
    prevRing = sm.ring;
    res.samples.push_back(std::move(sm));
  }
  for (const Mark& m : track.marks) {
    PlanEvent e;
    e.t = res.samples[m.frame].t;
    e.type = m.grasp ? "grasp" : "release";
    e.arm = sideName(m.arm);
    e.grasp = m.graspId;
    res.events.push_back(e);
  }
  // A release event carries the id of the grasp it ends: the arm's last grasp before it.
  for (size_t i = 0; i < res.events.size(); ++i)
    if (res.events[i].type == "release")
      for (size_t j = i; j-- > 0;)
        if (res.events[j].type == "grasp" && res.events[j].arm == res.events[i].arm) {
          res.events[i].grasp = res.events[j].grasp;
          break;
        }
  // (Replanning: a release by an arm that held the ring when the plan began.)
  if (initialGrasp)
    for (auto& e : res.events)
      if (e.type == "release" && e.grasp < 0) e.grasp = initialGrasp[e.arm == "left" ? 1 : 0];
  for (auto& e : res.events) e.graspName = e.grasp >= 0 ? w.grasps()[e.grasp].name : "";
  std::stable_sort(res.events.begin(), res.events.end(), [](const PlanEvent& a, const PlanEvent& b) { return a.t < b.t; });
}

namespace {

// One solve's clock, deadline and level-1 planner, shared by the solve and the replan.
struct SolveRun {
  Clock::time_point t0 = Clock::now();
  Clock::time_point deadline;
  ob::PlannerTerminationCondition ptc;
  SolveResult res;

  SolveRun(const Scenario& s, const SolveOptions& o)
      : deadline(t0 + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(o.timeLimit > 0 ? o.timeLimit : s.timeLimit))),
        ptc([d = deadline] { return Clock::now() >= d; }) {}

  SolveResult fail(std::string why, std::string phase) {
    res.failure = std::move(why);
    res.failedPhase = std::move(phase);
    res.tTotal = since(t0);
    return res;
  }

  // Level 1 from `from` to the scenario's goal (card frame); false and res.failure on failure.
  bool ringPath(const Scenario& s, const SolveOptions& o, const sim::Pose& from, bool checkPoses,
                RingQueryResult& ring) {
    auto ringWorld = makeRingWorld(s);
    if (checkPoses) checkScenarioPoses(s, *ringWorld);
    auto roadmap = std::make_shared<Roadmap>(Roadmap::load(s.roadmap));
    RingPlannerParams params;
    params.resolution = s.resolution;
    RingPlanner ringPlanner(ringWorld, roadmap, params, o.seed);
    res.tSetup += since(t0);
    ring = ringPlanner.query(from, s.ringGoal, ptc);
    res.tRing = ring.seconds;
    if (ring.solved) return true;
    fail("ring path: " + ring.failure, ptc ? "time_limit" : "ring_planning");
    return false;
  }

  // The level-1 path in world coordinates; sets the result's start/goal and joint names.
  std::vector<sim::Pose> worldPath(const RingQueryResult& ring, const ManipWorld& w) {
    std::vector<sim::Pose> path;
    for (const auto& p : ring.path) path.push_back(w.cardPose() * p);
    res.startRing = path.front();
    res.goalRing = path.back();
    res.joints = w.robot().planJointNames();
    return path;
  }

  SolveResult succeed(const Track& track, const ManipWorld& w, const int* initialGrasp) {
    toResult(track, w, res, initialGrasp);
    res.graspSwitches = track.switches;
    res.success = true;
    res.tTotal = since(t0);
    return res;
  }
};

}  // namespace

SolveResult solveTwoLevel(const Scenario& s, const SolveOptions& o) {
  SolveRun run(s, o);
  RingQueryResult ring;
  if (!run.ringPath(s, o, s.ringStart, true, ring)) return run.res;

  const auto tw = Clock::now();
  ManipWorld w(s, o.savedSceneXml);
  run.res.tSetup += since(tw);
  const std::vector<sim::Pose> path = run.worldPath(ring, w);
  Search search(w, path, o, run.ptc, run.res);
  std::string why, phase;
  auto track = search.run(why, phase);
  if (!track) return run.fail(why, phase);
  search.simplifyMotions(*track);
  return run.succeed(*track, w, nullptr);
}

SolveResult solveFromState(const Scenario& s, const ResumeState& st, const SolveOptions& o) {
  SolveRun run(s, o);
  ManipWorld w(s, o.savedSceneXml);
  if (st.qpos.size() != static_cast<size_t>(w.model()->nq))
    return run.fail("the state has " + std::to_string(st.qpos.size()) + " qpos values, the scene " +
                        std::to_string(w.model()->nq),
                    "input");
  // Level 1 from the ring's current pose, in the frame of the (current) card.
  const sim::Pose ringNow = w.puzzle().ringPose(st.qpos);
  RingQueryResult ring;
  if (!run.ringPath(s, o, w.cardPose().inverse() * ringNow, false, ring)) return run.res;

  const std::vector<sim::Pose> path = run.worldPath(ring, w);
  Search search(w, path, o, run.ptc, run.res);
  std::string why, phase;
  auto track = search.resume(st, why, phase);
  if (!track) return run.fail(why, phase);
  search.simplifyMotions(*track);
  return run.succeed(*track, w, st.grasp);
}

}  // namespace tangle::planner
