// The arm moves a level-2 track is made of: approach and grasp, hand-off, release and retreat,
// dragging the ring along the path, fingers opening and closing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "planner/manipulation/search.hpp"
#include "planner/manipulation/tuning.hpp"

namespace tangle::planner {

namespace {

constexpr const char* kNoApproachLine = "every approach line to the grasp is blocked or out of reach";
constexpr const char* kNoBackOffLine = "every back-off line from the grasp is blocked";

int fingerSteps(double a, double b) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(b - a) / tuning::kFingerStep)));
}

}  // namespace

namespace ob = ompl::base;
using namespace tuning;
using plan::Holder;
using plan::Phase;
using FP = plan::FailedPhase;

// Free arm `s` from its configuration in `from` to the grasp configuration in `graspState`:
// plan to the pre-grasp, approach along the tool axis, close. The ring is held by `holder`.
bool Search::approach(Track& t, Arm s, const Grasp& g, const std::vector<double>& from,
                      const std::vector<double>& graspState, Holder holder) {
  const std::vector<ArmQ> line = approachLine(s, graspState);
  if (line.empty()) return fail(kNoApproachLine, FP::Handoff);
  return approachAlong(t, s, g, from, line, holder);
}

// The approach line is a back-off line from the grasp (fingers open), reversed: it ends exactly there.
std::vector<ArmQ> Search::approachLine(Arm s, const std::vector<double>& graspState) {
  std::vector<double> open = graspState;
  w_.robot().setFingers(open, s, Robot::kFingerOpen);
  std::vector<ArmQ> line = backOff(s, open, d_.get());
  std::reverse(line.begin(), line.end());
  return line;
}

bool Search::approachAlong(Track& t, Arm s, const Grasp& g, const std::vector<double>& from,
                           const std::vector<ArmQ>& line, Holder holder) {
  // A free hand is open, except after a replan that caught it half open (mid-release, maybe
  // close to the card): then it moves as it is and opens at the pre-grasp, clear of the card.
  const double f0 = w_.robot().fingers(from, s);
  const bool openAtStart = std::abs(f0 - Robot::kFingerOpen) < 1e-6;
  std::vector<double> moving = from;
  if (openAtStart) w_.robot().setFingers(moving, s, Robot::kFingerOpen);
  ++st_.armPlanningCalls;
  const std::uint64_t seed = nextArmSeed();
  const ArmPlan p = planArmMotion(w_, s, moving, w_.robot().getArm(moving, s), line.front(), ptc_, seed);
  st_.time.armPlanning += p.planSeconds;
  if (!p.ok) return fail("arm planning to the pre-grasp failed: " + p.why, FP::Handoff);
  if (openAtStart) fingers(t, moving, s, f0, Robot::kFingerOpen, holder, Phase::Approach);
  t.motions.push_back({t.frames.size(), p.path.size(), s, p.waypoints, moving, holder, Phase::Approach, seed});
  for (const ArmQ& q : p.path) push(t, moving, s, q, holder, Phase::Approach);
  if (!openAtStart) fingers(t, moving, s, f0, Robot::kFingerOpen, holder, Phase::Approach);
  for (const ArmQ& q : line) push(t, moving, s, q, holder, Phase::Approach);
  fingers(t, moving, s, Robot::kFingerOpen, g.closedFinger, holder, Phase::Grasp);
  t.frames.back().holder = plan::withArm(holder, s, true);  // closed: s holds from here
  t.marks.push_back({t.frames.size() - 1, plan::EventType::Grasp, s, g.id});
  return true;
}

// Ring held by `holder` at the switch; candidate c's arm takes it; the holder lets go and
// retreats. Both straight lines are found first (cheap, and the usual reason a candidate
// fails); then the two free motions are planned at once, the holder's retreat on a second
// thread: it starts where both grasp and the holder's fingers are open, known in advance.
bool Search::handoff(Track& t, Arm holder, const Candidate& c, const std::vector<double>& atK) {
  const std::vector<ArmQ> line = approachLine(c.arm, c.state);
  if (line.empty()) return fail(kNoApproachLine, FP::Handoff);
  std::vector<double> released = c.state;
  w_.robot().setFingers(released, holder, Robot::kFingerOpen);
  const std::vector<ArmQ> back = backOff(holder, released, d_.get());
  if (back.empty()) return fail(kNoBackOffLine, FP::Retreat);
  const std::uint64_t retreatSeed = nextArmSeed();
  ArmPlan away;
  if (workers() > 1) {
    std::atomic<bool> cancel{false};
    const ob::PlannerTerminationCondition retreatPtc([&] { return cancel.load() || ptc_(); });
    std::thread worker([&] { away = planRetreat(holder, released, back, retreatPtc, retreatSeed); });
    // The candidate arm is still where it was (at rest, open, except right after a replan).
    const bool reached = approachAlong(t, c.arm, *c.grasp, atK, line, plan::holderOf(holder));
    if (!reached) cancel = true;
    const auto waitStart = std::chrono::steady_clock::now();
    worker.join();
    // The part of the retreat's planning the approach did not hide.
    st_.time.armPlanning += std::chrono::duration<double>(std::chrono::steady_clock::now() - waitStart).count();
    ++st_.armPlanningCalls;
    if (!reached) return false;
  } else {  // one thread: the same two plans (same seeds), one after the other
    const bool reached = approachAlong(t, c.arm, *c.grasp, atK, line, plan::holderOf(holder));
    ++st_.armPlanningCalls;
    if (!reached) return false;
    away = planRetreat(holder, released, back, ptc_, retreatSeed);
    st_.time.armPlanning += away.planSeconds;
  }
  // The old holder opens, backs off along its tool axis and goes to its rest pose.
  t.marks.push_back({t.frames.size(), plan::EventType::Release, holder, -1});  // the first opening frame
  std::vector<double> both = t.frames.back().state;
  fingers(t, both, holder, w_.robot().fingers(both, holder), Robot::kFingerOpen, plan::holderOf(c.arm), Phase::Release);
  return appendRetreat(t, holder, released, plan::holderOf(c.arm), back, away, retreatSeed);
}

// A straight tool line away from the grasp: along -approach first, then tilted toward the tube.
std::vector<ArmQ> Search::backOff(Arm s, const std::vector<double>& state, mjData* d) const {
  for (const auto& dir : kLineDirections) {
    auto line = toolLine(w_, d, s, state, dir, kPreGraspDistance, kLineMaxDistance, false);
    if (!line.empty()) return line;
  }
  return {};
}

// Arm s, at the end of back-off line `back` from `state`, to its rest pose. Reads only its
// arguments and the world, so it may run beside the search.
ArmPlan Search::planRetreat(Arm s, const std::vector<double>& state, const std::vector<ArmQ>& back,
                            const ob::PlannerTerminationCondition& ptc, std::uint64_t seed) const {
  std::vector<double> from = state;
  w_.robot().setArm(from, s, back.back());
  return planArmMotion(w_, s, from, back.back(), rest(s), ptc, seed);
}

bool Search::appendRetreat(Track& t, Arm s, std::vector<double> state, Holder holder, const std::vector<ArmQ>& back,
                           const ArmPlan& p, std::uint64_t seed) {
  if (!p.ok) return fail("arm planning to the rest pose failed: " + p.why, FP::Retreat);
  for (const ArmQ& q : back) push(t, state, s, q, holder, Phase::Retreat);
  const Phase phase = holder == Holder::None ? Phase::Rest : Phase::Retreat;
  t.motions.push_back({t.frames.size(), p.path.size(), s, p.waypoints, state, holder, phase, seed});
  for (const ArmQ& q : p.path) push(t, state, s, q, holder, phase);
  return true;
}

bool Search::retreat(Track& t, Arm s, const std::vector<double>& state, Holder holder) {
  const std::vector<ArmQ> back = backOff(s, state, d_.get());
  if (back.empty()) return fail(kNoBackOffLine, FP::Retreat);
  const std::uint64_t seed = nextArmSeed();
  ++st_.armPlanningCalls;
  const ArmPlan p = planRetreat(s, state, back, ptc_, seed);
  st_.time.armPlanning += p.planSeconds;
  return appendRetreat(t, s, state, holder, back, p, seed);
}

bool Search::finalRelease(Track& t, Arm s, const Grasp& g) {
  std::vector<double> state = t.frames.back().state;
  t.marks.push_back({t.frames.size(), plan::EventType::Release, s, g.id});  // the first opening frame
  fingers(t, state, s, g.closedFinger, Robot::kFingerOpen, Holder::None, Phase::Release);
  if (!retreat(t, s, t.frames.back().state, Holder::None)) {
    lastPhase_ = FP::FinalRelease;
    return false;
  }
  return true;
}

void Search::appendFollow(Track& t, Arm arm, int i, const FollowResult& f, std::vector<double> state) const {
  for (int k = i; k <= f.last; ++k) {
    w_.robot().setArm(state, arm, f.q[static_cast<size_t>(k - i)]);
    w_.setRing(state, path_[static_cast<size_t>(k)]);
    t.frames.push_back({state, plan::holderOf(arm), Phase::Ring});
  }
}

void Search::fingers(Track& t, std::vector<double>& state, Arm s, double from, double to, Holder holder,
                     Phase phase) const {
  const int n = fingerSteps(from, to);
  for (int k = 1; k <= n; ++k) {
    w_.robot().setFingers(state, s, k == n ? to : from + (to - from) * k / n);
    t.frames.push_back({state, holder, phase});
  }
}

void Search::push(Track& t, std::vector<double>& state, Arm s, const ArmQ& q, Holder holder, Phase phase) const {
  w_.robot().setArm(state, s, q);
  t.frames.push_back({state, holder, phase});
}

// The seed of the next arm plan: the solve's seed and the plan's place in the search's
// (single-threaded, deterministic) order, mixed (splitmix64) so nearby seeds draw unrelated streams.
std::uint64_t Search::nextArmSeed() {
  std::uint64_t z = o_.seed * 0x9E3779B97F4A7C15ull + ++armPlans_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

bool Search::fail(std::string why, FP phase) {
  if (searchDebug()) std::fprintf(stderr, "    fail (%s): %s\n", plan::nameString(phase).c_str(), why.c_str());
  lastFailure_ = std::move(why);
  lastPhase_ = phase;
  return false;
}

}  // namespace tangle::planner
