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
  const GripLine line = approachLine(s, g, graspState);
  if (line.line.empty()) return fail(kNoApproachLine, FP::Handoff);
  return approachAlong(t, s, g, from, line, holder);
}

Search::GripLine Search::looseGrip(Arm s, const std::vector<double>& state, double closed) {
  // The widest clear opening on the finger samples' grid, then down from there until one has a
  // back-off line (a narrower opening may clear the card but not the tube).
  const int n = fingerSteps(closed, Robot::kFingerOpen);
  auto at = [&](int j) { return j == n ? Robot::kFingerOpen : closed + (Robot::kFingerOpen - closed) * j / n; };
  int widest = 0;
  std::vector<double> q = state;
  for (int k = 1; k <= 2 * n; ++k) {
    w_.robot().setFingers(q, s, closed + (Robot::kFingerOpen - closed) * k / (2 * n));
    if (!w_.checkFingers(q, s).valid) break;
    if (k % 2 == 0) widest = k / 2;
  }
  for (int j = widest, tries = 0; j >= 1 && tries < kLooseGripTries; --j, ++tries) {
    if (!fingersClear(state, s, closed, at(j))) continue;
    std::vector<double> open = state;
    w_.robot().setFingers(open, s, at(j));
    std::vector<ArmQ> line = backOff(s, open, d_.get());
    if (!line.empty()) return {at(j), std::move(line)};
  }
  return {};
}

// The approach line is a back-off line from the grasp (fingers opened), reversed: it ends exactly there.
Search::GripLine Search::approachLine(Arm s, const Grasp& g, const std::vector<double>& graspState) {
  GripLine line = looseGrip(s, graspState, g.closedFinger);
  std::reverse(line.line.begin(), line.line.end());
  return line;
}

bool Search::approachAlong(Track& t, Arm s, const Grasp& g, const std::vector<double>& from, const GripLine& line,
                           Holder holder) {
  // The hand moves with its fingers as they are (open, or as a partial release or a replan left
  // them) and sets them to the line's opening at the pre-grasp, clear of the card.
  const double f0 = w_.robot().fingers(from, s);
  std::vector<double> moving = from;
  ++st_.armPlanningCalls;
  const std::uint64_t seed = nextArmSeed();
  const ArmPlan p = planArmMotion(w_, s, moving, w_.robot().getArm(moving, s), line.line.front(), ptc_, seed);
  st_.time.armPlanning += p.planSeconds;
  if (!p.ok) return fail("arm planning to the pre-grasp failed: " + p.why, FP::Handoff);
  t.motions.push_back({t.frames.size(), p.path.size(), s, p.waypoints, moving, holder, Phase::Approach, seed});
  for (const ArmQ& q : p.path) push(t, moving, s, q, holder, Phase::Approach);
  if (std::abs(f0 - line.opening) > 1e-9) fingers(t, moving, s, f0, line.opening, holder, Phase::Approach);
  for (const ArmQ& q : line.line) push(t, moving, s, q, holder, Phase::Approach);
  fingers(t, moving, s, line.opening, g.closedFinger, holder, Phase::Grasp);
  t.frames.back().holder = plan::withArm(holder, s, true);  // closed: s holds from here
  t.marks.push_back({t.frames.size() - 1, plan::EventType::Grasp, s, g.id});
  return true;
}

// Ring held by `holder` at the switch; candidate c's arm takes it; the holder lets go and
// retreats. Both straight lines are found first (cheap, and the usual reason a candidate
// fails); then the two free motions are planned at once, the holder's retreat on a second
// thread: it starts where both grasp and the holder's fingers are open, known in advance.
bool Search::handoff(Track& t, Arm holder, const Candidate& c, const std::vector<double>& atK) {
  const GripLine line = approachLine(c.arm, *c.grasp, c.state);
  if (line.line.empty()) return fail(kNoApproachLine, FP::Handoff);
  const double held = w_.robot().fingers(c.state, holder);
  const GripLine release = looseGrip(holder, c.state, held);
  if (release.line.empty()) return fail(kNoBackOffLine, FP::Retreat);
  std::vector<double> released = c.state;
  w_.robot().setFingers(released, holder, release.opening);
  const std::vector<ArmQ>& back = release.line;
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
  fingers(t, both, holder, held, release.opening, plan::holderOf(c.arm), Phase::Release);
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
  const GripLine release = looseGrip(s, state, g.closedFinger);
  if (release.line.empty()) return fail(kNoBackOffLine, FP::FinalRelease);
  t.marks.push_back({t.frames.size(), plan::EventType::Release, s, g.id});  // the first opening frame
  fingers(t, state, s, g.closedFinger, release.opening, Holder::None, Phase::Release);
  const std::uint64_t seed = nextArmSeed();
  ++st_.armPlanningCalls;
  const ArmPlan p = planRetreat(s, state, release.line, ptc_, seed);
  st_.time.armPlanning += p.planSeconds;
  if (!appendRetreat(t, s, state, Holder::None, release.line, p, seed)) {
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

bool Search::fingersClear(const std::vector<double>& state, Arm s, double from, double to) const {
  std::vector<double> q = state;
  const int n = 2 * fingerSteps(from, to);  // the samples fingers() makes and their midpoints
  for (int k = 0; k <= n; ++k) {
    w_.robot().setFingers(q, s, k == n ? to : from + (to - from) * k / n);
    if (const auto c = w_.checkFingers(q, s); !c.valid) {
      if (searchDebug())
        std::fprintf(stderr, "    fingers %.3f -> %.3f at %d/%d: %s\n", from, to, k, n, w_.describeTransit(c).c_str());
      return false;
    }
  }
  return true;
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
