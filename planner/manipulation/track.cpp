#include "planner/manipulation/track.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "planner/manipulation/parallel.hpp"
#include "planner/manipulation/tuning.hpp"

namespace tangle::planner {

using namespace tuning;

void Track::append(const Track& b) {
  const size_t off = frames.size();
  frames.insert(frames.end(), b.frames.begin(), b.frames.end());
  for (Mark m : b.marks) {
    m.frame += off;
    marks.push_back(m);
  }
  for (Motion mo : b.motions) {
    mo.first += off;
    motions.push_back(std::move(mo));
  }
  switches += b.switches;
}

void Track::dropFirstFrame() {
  if (frames.empty()) return;
  frames.erase(frames.begin());
  for (Mark& m : marks) m.frame = m.frame > 0 ? m.frame - 1 : 0;
  for (Motion& mo : motions) mo.first = mo.first > 0 ? mo.first - 1 : 0;
}

bool simplifyMotions(Track& t, const ManipWorld& w, const ompl::base::PlannerTerminationCondition& ptc, int workers,
                     double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::optional<ArmPlan>> simplified(t.motions.size());
  forEachParallel(
      t.motions.size(), std::max(1, workers),
      [&](size_t j, int) {
        const Motion& mo = t.motions[j];
        simplified[j] = simplifyArmMotion(w, mo.side, mo.base, mo.waypoints, mo.seed);
      },
      [&] { return static_cast<bool>(ptc); });
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (std::any_of(simplified.begin(), simplified.end(), [](const auto& s) { return !s; })) return false;
  for (size_t j = t.motions.size(); j-- > 0;) {
    const Motion& mo = t.motions[j];
    std::vector<Frame> fresh;
    fresh.reserve(simplified[j]->path.size());
    for (const ArmQ& q : simplified[j]->path) {
      std::vector<double> st = mo.base;
      w.robot().setArm(st, mo.side, q);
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
  return true;
}

namespace {

// Which of the plan's joints are continuous (unwrapped in the output).
std::vector<bool> continuousJoints(const ManipWorld& w, const std::vector<int>& adr) {
  std::vector<bool> continuous(adr.size(), false);
  for (Arm sd : {Arm::Right, Arm::Left})
    for (int k = 0; k < 7; ++k)
      if (w.robot().arm(sd).continuous[k])
        for (size_t j = 0; j < adr.size(); ++j)
          if (adr[j] == w.robot().arm(sd).qposAdr[k]) continuous[j] = true;
  return continuous;
}

// Frames -> samples with time stamps. Continuous joints are unwrapped: the search may reach a
// pose as q + 2 pi k, the same configuration, but the output must not jump.
std::vector<plan::Sample> samplesOf(const Track& track, const ManipWorld& w) {
  const std::vector<int> adr = w.robot().planQposAdr();
  const std::vector<bool> continuous = continuousJoints(w, adr);
  const double radius = w.puzzle().ring.centreRadius + w.puzzle().ring.tubeRadius;
  std::vector<plan::Sample> out;
  out.reserve(track.frames.size());
  double t = 0;
  for (size_t i = 0; i < track.frames.size(); ++i) {
    const Frame& f = track.frames[i];
    plan::Sample sm;
    for (int a : adr) sm.q.push_back(f.state[a]);
    sm.ring = w.puzzle().ringPose(f.state);
    if (i > 0) {
      const plan::Sample& prev = out.back();
      for (size_t k = 0; k < sm.q.size(); ++k)
        if (continuous[k]) sm.q[k] = prev.q[k] + std::remainder(sm.q[k] - prev.q[k], 2 * M_PI);
      double dq = 0;
      for (size_t k = 0; k < sm.q.size(); ++k) dq = std::max(dq, std::abs(sm.q[k] - prev.q[k]));
      const double dr = (sm.ring.p - prev.ring.p).norm() + radius * sim::angleBetween(sm.ring.q, prev.ring.q);
      t += std::max({dq / kJointSpeed, dr / kRingSpeed, kMinDt});
    }
    sm.t = t;
    sm.holder = f.holder;
    sm.phase = f.phase;
    out.push_back(std::move(sm));
  }
  return out;
}

}  // namespace

void fillPlan(const Track& track, const ManipWorld& w, const plan::Hold& initial, plan::Plan& p) {
  p.samples = samplesOf(track, w);
  p.events.clear();
  for (const Mark& m : track.marks) p.events.push_back({p.samples[m.frame].t, m.type, m.arm, m.graspId, ""});
  // A release event carries the id of the grasp it ends: the arm's last grasp before it, or
  // (replanning) the grasp it held when the plan began.
  for (size_t i = 0; i < p.events.size(); ++i) {
    plan::Event& e = p.events[i];
    if (e.type != plan::EventType::Release) continue;
    bool found = false;
    for (size_t j = i; j-- > 0 && !found;)
      if (p.events[j].type == plan::EventType::Grasp && p.events[j].arm == e.arm) {
        e.grasp = p.events[j].grasp;
        found = true;
      }
    if (!found && e.grasp < 0) e.grasp = initial.graspOf(e.arm);
  }
  for (plan::Event& e : p.events) e.graspName = e.grasp >= 0 ? w.grasps()[static_cast<size_t>(e.grasp)].name : "";
  std::stable_sort(p.events.begin(), p.events.end(), [](const plan::Event& a, const plan::Event& b) { return a.t < b.t; });
}

}  // namespace tangle::planner
