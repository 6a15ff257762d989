#include "exec/replanning.hpp"

#include <algorithm>
#include <chrono>
#include <exception>

namespace tangle::exec {

void Replanning::request(double t, std::string reason) {
  if (!replanner_ || pending_ || static_cast<int>(records_.size()) >= o_.maxReplans) return;
  pending_ = true;
  holdT_ = t;
  replanAt_ = t + o_.settle;
  replanLatest_ = t + o_.settleMax;
  reason_ = std::move(reason);
}

bool Replanning::due(double t, const mjData* d, const ExecScene& scene) const {
  if (!pending_ || t < replanAt_ - 1e-9) return false;
  const double speed = Eigen::Vector3d(d->qvel + scene.ringDof).norm();
  const double spin = Eigen::Vector3d(d->qvel + scene.ringDof + 3).norm();
  return (speed < o_.settledSpeed && spin < o_.settledSpin) || t >= replanLatest_ - 1e-9;
}

void Replanning::replan(double t, const mjModel* m, mjData* d, const ExecScene& scene, const plan::Hold& hold,
                        plan::Plan& p, size_t seg, size_t nextEvent) {
  pending_ = false;
  mj_kinematics(m, d);
  ExecState es;
  es.t = t;
  es.reason = reason_;
  es.qpos.assign(d->qpos, d->qpos + m->nq);
  es.hold = hold;
  es.ring = bodyPose(d, scene.puzzle.ringBody);
  es.card = scene.puzzle.cardPose(m);
  es.goalRing = p.goalRing;
  ReplanRecord rec;
  rec.t = t;
  rec.reason = reason_;
  const auto w0 = std::chrono::steady_clock::now();
  std::optional<plan::Plan> fresh;
  try {
    fresh = replanner_(es, rec.failure);
  } catch (const std::exception& ex) {
    rec.failure = std::string("the replanner threw: ") + ex.what();
  }
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  rec.success = fresh.has_value() && !fresh->samples.empty();
  if (rec.success) {
    splice(p, *fresh, t, seg, nextEvent);
  } else {
    if (rec.failure.empty()) rec.failure = "the replanner returned no plan";
    // The old plan carries on from where it stopped: its rest is delayed by the stop.
    const double delay = t - holdT_;
    for (size_t j = seg + 1; j < p.samples.size(); ++j) p.samples[j].t += delay;
    for (size_t j = nextEvent; j < p.events.size(); ++j) p.events[j].t += delay;
  }
  records_.push_back(rec);
}

// Keeps what was played (samples up to seg, events before nextEvent), then the new plan
// shifted to start at t.
void Replanning::splice(plan::Plan& p, const plan::Plan& fresh, double t, size_t seg, size_t nextEvent) {
  p.samples.resize(seg + 1);
  p.events.resize(nextEvent);
  for (plan::Sample s : fresh.samples) {
    s.t += t;
    p.samples.push_back(std::move(s));
  }
  for (plan::Event e : fresh.events) {
    e.t += t;
    p.events.push_back(std::move(e));
  }
  p.goalRing = fresh.goalRing;
  p.goalSupport = fresh.goalSupport;
  p.graspSwitches += fresh.graspSwitches;
  // A resting end's marks: the lift keeps what was played of it, the drop moves to the new end
  // (the replan ends at the same free goal, SolveContext::setRingGoal).
  // A replan made during the lift lifts the rest of the way (its own lift mark, from its first
  // sample, to the same free pose): the played lift goes on into it.
  const int last = static_cast<int>(p.samples.size()) - 1;
  for (plan::SupportContact& c : p.supportContacts) {
    if (c.segment == "drop") {
      c.from = c.to = last;
      continue;
    }
    c.to = std::min(c.to, static_cast<int>(seg));
    for (const plan::SupportContact& f : fresh.supportContacts)
      if (f.segment == "lift" && c.to == static_cast<int>(seg)) {
        c.to = static_cast<int>(seg) + 1 + f.to;
        c.maxDepth = std::max(c.maxDepth, f.maxDepth);
      }
  }
}

}  // namespace tangle::exec
