#include "exec/disturbance.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sim/collision.hpp"
#include "sim/error.hpp"

namespace tangle::exec {
namespace {

using sim::CheckResult;
using sim::CollisionChecker;
using sim::ContactAllowance;

// A contact allowance under which only contacts touching a body with counts(body) count.
ContactAllowance onlyContactsOf(const mjModel* m, const std::function<bool(int)>& counts) {
  ContactAllowance a(m);
  std::vector<int> others;
  for (int b = 0; b < m->nbody; ++b)
    if (!counts(b)) others.push_back(b);
  a.allow(others, others);
  return a;
}

// How far a straight push of `length` m goes: it moves in steps of at most 0.5 mm and stops
// one step before the first fraction f at which `check(f)` (the state at f, and its
// description) finds a contact deeper than at the start; stoppedBy names that contact.
struct PushStop {
  double fraction = 1;
  std::string stoppedBy;
};
PushStop pushUntilContact(double length, const std::function<std::pair<CheckResult, std::string>(double)>& check) {
  constexpr double kStep = 0.0005;
  const double before = check(0).first.depth;
  const int n = std::max(1, static_cast<int>(std::ceil(length / kStep)));
  for (int i = 1; i <= n; ++i) {
    auto [c, desc] = check(static_cast<double>(i) / n);
    if (!c.valid && c.depth > before + 1e-5) return {static_cast<double>(i - 1) / n, std::move(desc)};
  }
  return {};
}

// The point of the tube's centre line (ring frame) nearest to p (ring frame).
Eigen::Vector3d nearestOnCentreLine(const sim::RingGeometry& g, const Eigen::Vector3d& p) {
  Eigen::Vector3d best = p;
  double bestSq = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : g.axes) {
    const Eigen::Vector3d ab = b - a;
    const double len = ab.squaredNorm();
    const double u = len > 0 ? std::clamp((p - a).dot(ab) / len, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d c = a + u * ab;
    if ((c - p).squaredNorm() < bestSq) {
      bestSq = (c - p).squaredNorm();
      best = c;
    }
  }
  return best;
}

// The ring turned by `angle` about its own axis with the tube sliding through the pads at
// `tool` (world): the pads keep the tube's centre line where it was between them. The ring is a
// polygon of capsules whose centre line lies up to R (1 - cos(half a segment's angle)) inside
// its circle (0.9 mm on the shipped ring), so a bare turn would push the tube up to that far
// into one pad; the turned ring is shifted so that the centre line's point nearest the tool is
// where it was.
sim::Pose slidThroughPads(const sim::RingGeometry& g, const sim::Pose& ring, double angle, const Eigen::Vector3d& tool) {
  const Eigen::Vector3d before = ring * nearestOnCentreLine(g, ring.inverse() * tool);
  sim::Pose p = ring;
  p.q = (ring.q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))).normalized();
  for (int it = 0; it < 4; ++it) p.p += before - p * nearestOnCentreLine(g, p.inverse() * tool);
  return p;
}

// "t=4.500 ring slip 10.0 of 10.0 mm (stopped: ...)"
std::string describeApplied(const AppliedDisturbance& a) {
  return "t=" + fmt("%.3f", a.t) + " " + a.target + " " + a.kind + " " + fmt("%.1f", a.applied * 1e3) + " of " +
         fmt("%.1f", a.asked * 1e3) + " mm" + (a.stoppedBy.empty() ? "" : " (stopped: " + a.stoppedBy + ")");
}

}  // namespace

DisturbanceSpec parseDisturbance(const std::string& text) {
  const std::string where = "--disturb";
  DisturbanceSpec d;
  bool haveTime = false, haveTarget = false, haveOffset = false;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) {
      if (comma >= text.size()) break;
      throw InputError(where, text, "empty item");
    }
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError(where, item, "expected key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "target") {
      if (value == "ring") d.target = DisturbanceSpec::Target::Ring;
      else if (value == "card") d.target = DisturbanceSpec::Target::Card;
      else throw InputError(where, "target", "must be ring or card, not '" + value + "'");
      haveTarget = true;
      continue;
    }
    double v = 0;
    try {
      size_t used = 0;
      v = std::stod(value, &used);
      if (used != value.size() || !std::isfinite(v)) throw std::invalid_argument(value);
    } catch (const std::exception&) {
      throw InputError(where, key, "'" + value + "' is not a number");
    }
    if (key == "t") {
      if (v < 0) throw InputError(where, "t", "must be >= 0");
      d.t = v;
      haveTime = true;
    } else if (key == "frac") {
      if (v < 0 || v > 1) throw InputError(where, "frac", "must be in [0, 1]");
      d.fraction = v;
      d.t = -1;
      haveTime = true;
    } else if (key == "dx" || key == "dy" || key == "dz") {
      if (std::abs(v) > 0.1) throw InputError(where, key, "must be at most 0.1 m");
      d.offset[key[1] - 'x'] = v;
      haveOffset = true;
    } else if (key == "slip") {
      if (std::abs(v) > 0.1) throw InputError(where, key, "must be at most 0.1 m");
      d.slip = v;
      d.bySlip = true;
    } else {
      throw InputError(where, key, "unknown key (t, frac, target, dx, dy, dz, slip)");
    }
  }
  if (!haveTime) throw InputError(where, text, "needs t=SECONDS or frac=FRACTION");
  if (!haveTarget) throw InputError(where, text, "needs target=ring|card");
  if (d.bySlip && haveOffset) throw InputError(where, "slip", "give either slip or dx/dy/dz, not both");
  if (d.bySlip && d.target == DisturbanceSpec::Target::Card) throw InputError(where, "slip", "is for target=ring");
  return d;
}

Disturbances::Disturbances(const std::vector<DisturbanceSpec>& specs, double planDuration, double clearance)
    : clearance_(clearance) {
  for (const DisturbanceSpec& ds : specs) pending_.push_back({ds, ds.t >= 0 ? ds.t : ds.fraction * planDuration});
  std::stable_sort(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) { return a.t < b.t; });
}

void Disturbances::applyDue(double t, const World& w, plan::Holder holder, plan::Plan& plan, size_t nextSample,
                            const std::function<void(std::string)>& askReplan) {
  while (next_ < pending_.size() && pending_[next_].t <= t + 1e-9 &&
         !(pending_[next_].spec.target == DisturbanceSpec::Target::Ring && holder == plan::Holder::Both)) {
    const DisturbanceSpec& ds = pending_[next_++].spec;
    mj_kinematics(w.m, w.d);
    if (ds.target == DisturbanceSpec::Target::Ring) {
      applied_.push_back(pushRing(t, w, ds, holder));
      continue;  // noticed by the ring deviation check at the next samples
    }
    const sim::Pose cardBefore = w.scene.puzzle.cardPose(w.m);
    applied_.push_back(pushCard(t, w, ds));
    mj_kinematics(w.m, w.d);
    const sim::Pose cardNow = w.scene.puzzle.cardPose(w.m);
    plan.goalRing = cardNow * cardBefore.inverse() * plan.goalRing;
    askReplan(cardConsequence(w, applied_.back(), plan, nextSample));
  }
}

AppliedDisturbance Disturbances::pushRing(double t, const World& w, const DisturbanceSpec& ds,
                                          plan::Holder holder) const {
  const mjModel* m = w.m;
  mjData* d = w.d;
  const sim::Puzzle& puzzle = w.scene.puzzle;
  AppliedDisturbance ad;
  ad.t = t;
  std::vector<double> q(d->qpos, d->qpos + m->nq);
  const sim::Pose ring = bodyPose(d, puzzle.ringBody);
  const plan::Arm arm = holder == plan::Holder::Left ? plan::Arm::Left : plan::Arm::Right;
  const Eigen::Vector3d tool(d->site_xpos + 3 * w.scene.toolSite[static_cast<size_t>(plan::index(arm))]);
  // A move of the ring: a turn about its own axis (slip), or a translation (push).
  const Eigen::Vector3d shift = ds.offset;
  double slip = ds.slip;
  const bool held = holder != plan::Holder::None;
  if (held && !ds.bySlip) {
    // Only the tube's own direction at the grasp gets through the pads.
    const Eigen::Vector3d toolLocal = ring.inverse() * tool;
    const Eigen::Vector3d tangentLocal = Eigen::Vector3d(-toolLocal.y(), toolLocal.x(), 0).normalized();
    slip = ds.offset.dot(ring.q * tangentLocal);
  }
  const bool turn = held || ds.bySlip;
  ad.target = "ring";
  ad.kind = held ? "slip" : "push";
  ad.asked = turn ? std::abs(slip) : shift.norm();
  auto movedBy = [&](double f) {
    const double angle = f * slip / puzzle.ring.centreRadius;
    if (held) return slidThroughPads(puzzle.ring, ring, angle, tool);
    sim::Pose p = ring;
    if (turn)
      p.q = (ring.q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))).normalized();
    else
      p.p += f * shift;
    return p;
  };
  // Only the ring's contacts count, and not those with the hand that holds it.
  ContactAllowance onlyRing = onlyContactsOf(m, [&](int b) { return b == puzzle.ringBody; });
  if (held) {
    const std::vector<int> handBodies = sim::subtreeBodies(m, w.scene.palmOf(arm)), ringBody{puzzle.ringBody};
    onlyRing.allow(handBodies, ringBody);
  }
  const CollisionChecker checker(m, sim::CheckerOptions{0.0, clearance_});
  const PushStop stop = pushUntilContact(ad.asked, [&](double fr) {
    puzzle.setRingPose(q, movedBy(fr));
    const CheckResult c = checker.check(q, &onlyRing);
    return std::make_pair(c, c.valid ? std::string() : checker.describe(c));
  });
  ad.applied = stop.fraction * ad.asked;
  ad.stoppedBy = stop.stoppedBy;
  const sim::Pose moved = movedBy(stop.fraction);
  if (held) {
    // The slip is imposed: the ring is put where it slid to, the grip stays shut on it. Its
    // velocity stays the hand's (the free joint's angular velocity is in the body frame, which
    // turned by the slip).
    const int adr = puzzle.ringQposAdr;
    moved.toMujoco(d->qpos + adr, d->qpos + adr + 3);
    mjtNum* omega = d->qvel + w.scene.ringDof + 3;
    const Eigen::Vector3d local = (moved.q.conjugate() * ring.q) * Eigen::Vector3d(omega[0], omega[1], omega[2]);
    for (int k = 0; k < 3; ++k) omega[k] = local[k];
    mj_kinematics(m, d);
  }
  ad.failure = w.constraints.ringMoved(d, holder, moved);
  ad.text = describeApplied(ad);
  return ad;
}

// The card (static, the stand is its child) moves in the model. Only the card's (and stand's)
// contacts count: the rest was checked by the planner.
AppliedDisturbance Disturbances::pushCard(double t, const World& w, const DisturbanceSpec& ds) const {
  mjModel* m = w.m;
  const int card = w.scene.puzzle.cardBody;
  AppliedDisturbance ad;
  ad.t = t;
  const std::vector<double> q(w.d->qpos, w.d->qpos + m->nq);
  const ContactAllowance notCard =
      onlyContactsOf(m, [&](int b) { return w.scene.category[static_cast<size_t>(b)] == kCard; });
  const Eigen::Vector3d cardPos(m->body_pos + 3 * card);
  auto placeCard = [&](double f) {
    for (int i = 0; i < 3; ++i) m->body_pos[3 * card + i] = cardPos[i] + f * ds.offset[i];
  };
  ad.target = "card";
  ad.kind = "push";
  ad.asked = ds.offset.norm();
  // (The checker copies the model, so each trial placement gets a checker of its own.)
  const PushStop stop = pushUntilContact(ad.asked, [&](double fr) {
    placeCard(fr);
    const CollisionChecker trial(m, sim::CheckerOptions{0.0, clearance_});
    const CheckResult c = trial.check(q, &notCard);
    return std::make_pair(c, c.valid ? std::string() : trial.describe(c));
  });
  placeCard(stop.fraction);
  ad.applied = stop.fraction * ad.asked;
  ad.stoppedBy = stop.stoppedBy;
  ad.text = describeApplied(ad);
  return ad;
}

std::string Disturbances::cardConsequence(const World& w, const AppliedDisturbance& ad, const plan::Plan& plan,
                                          size_t nextSample) const {
  const mjModel* m = w.m;
  const sim::Puzzle& puzzle = w.scene.puzzle;
  const ContactAllowance notCard =
      onlyContactsOf(m, [&](int b) { return w.scene.category[static_cast<size_t>(b)] == kCard; });
  std::vector<double> q(w.d->qpos, w.d->qpos + m->nq);
  std::string why = "card moved " + fmt("%.1f", ad.applied * 1e3) + " mm";
  const CollisionChecker checker(m);
  for (size_t j = nextSample; j < plan.samples.size(); ++j) {
    const plan::Sample& ps = plan.samples[j];
    for (const Servo& sv : w.servos.all()) q[static_cast<size_t>(sv.qposAdr)] = ps.q[static_cast<size_t>(sv.planIndex)];
    ps.ring.toMujoco(q.data() + puzzle.ringQposAdr, q.data() + puzzle.ringQposAdr + 3);
    const CheckResult c = checker.check(q, &notCard);
    if (!c.valid)
      return why + ": the plan's sample " + std::to_string(j) + " (t = " + fmt("%.2f", ps.t) + " s) collides: " +
             checker.describe(c);
  }
  return why + ": the plan stays collision-free but the goal moved with the card";
}

}  // namespace tangle::exec
