#include "exec/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace tangle::exec {

void Measurements::step(double t, const mjModel* m, const mjData* d, const Servos& servos, const ExecScene& scene,
                        const RingConstraints& constraints, plan::Holder holder) {
  const auto& all = servos.all();
  for (size_t k = 0; k < all.size(); ++k) {
    const double err = std::abs(d->qpos[all[k].qposAdr] - servos.reference(k));
    if (err > jointMax_[k]) {
      jointMax_[k] = err;
      jointMaxTime_[k] = t;
    }
    groupSq_[all[k].group] += err * err;
    ++groupN_[all[k].group];
  }
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist >= 0) continue;
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    const double depth = -con.dist;
    if (constraints.contactAllowed(b1, b2, holder)) {
      bool imposed = false;
      for (std::size_t a = 0; a < 2; ++a)
        if (openHold_[a] >= 0 && (scene.hand[a][static_cast<size_t>(b1)] || scene.hand[a][static_cast<size_t>(b2)])) {
          HoldRecord& h = m_.holds[static_cast<size_t>(openHold_[a])];
          // Just after an imposed slip the pads sit where the slip put the tube (deeper where
          // they span a joint of the capsule chain): the disturbance's depth, not physics'.
          imposed = t < imposedUntil_[a] - 1e-9;
          double& slot = imposed ? h.imposedGripDepth : h.gripDepth;
          slot = std::max(slot, depth);
        }
      if (!imposed && depth > m_.gripPenetration) {
        m_.gripPenetration = depth;
        m_.gripPenetrationTime = t;
        m_.gripPenetrationPair = geomLabel(m, con.geom1) + " vs " + geomLabel(m, con.geom2);
      }
      continue;
    }
    int c1 = scene.category[static_cast<size_t>(b1)], c2 = scene.category[static_cast<size_t>(b2)];
    if (c1 > c2) std::swap(c1, c2);
    double& slot = byCategory_[{c1, c2}];
    slot = std::max(slot, depth);
    if (depth > m_.maxPenetration) {
      m_.maxPenetration = depth;
      m_.penetrationTime = t;
      m_.penetrationPair = geomLabel(m, con.geom1) + " vs " + geomLabel(m, con.geom2);
    }
  }
  slip(d, scene);
}

void Measurements::slip(const mjData* d, const ExecScene& scene) {
  for (std::size_t a = 0; a < 2; ++a) {
    if (openHold_[a] < 0) continue;
    const sim::Pose now = ringInTool(d, scene, a == 0 ? plan::Arm::Right : plan::Arm::Left);
    HoldRecord& h = m_.holds[static_cast<size_t>(openHold_[a])];
    h.maxSlip = std::max(h.maxSlip, (now.p - holdRef_[a].p).norm());
    h.maxSlipAngle = std::max(h.maxSlipAngle, sim::angleBetween(now.q, holdRef_[a].q));
  }
}

void Measurements::holdStarted(plan::Arm a, int grasp, double tGrasp, double gripSeconds, bool stood,
                               const mjData* d, const ExecScene& scene) {
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  HoldRecord h;
  h.arm = plan::nameString(a);
  h.grasp = grasp;
  h.tGrasp = tGrasp;
  h.gripSeconds = gripSeconds;
  h.gripStood = stood;
  openHold_[i] = static_cast<int>(m_.holds.size());
  m_.holds.push_back(h);
  holdRef_[i] = ringInTool(d, scene, a);
}

void Measurements::holdEnded(plan::Arm a, double t) {
  const std::size_t i = static_cast<std::size_t>(plan::index(a));
  if (openHold_[i] >= 0) m_.holds[static_cast<size_t>(openHold_[i])].tRelease = t;
  openHold_[i] = -1;
}

void Measurements::rebaseHolds(const mjData* d, const ExecScene& scene, double imposedRelax) {
  for (std::size_t a = 0; a < 2; ++a) {
    if (openHold_[a] < 0) continue;
    const sim::Pose now = ringInTool(d, scene, a == 0 ? plan::Arm::Right : plan::Arm::Left);
    HoldRecord& h = m_.holds[static_cast<size_t>(openHold_[a])];
    const double dp = (now.p - holdRef_[a].p).norm(), da = sim::angleBetween(now.q, holdRef_[a].q);
    h.imposedSlip += dp;
    h.imposedSlipAngle += da;
    if (dp > 0 || da > 0) imposedUntil_[a] = d->time + imposedRelax;
    holdRef_[a] = now;
  }
}

sim::Pose ringInTool(const mjData* d, const ExecScene& scene, plan::Arm a) {
  return sitePose(d, scene.toolSite[static_cast<std::size_t>(plan::index(a))]).inverse() *
         bodyPose(d, scene.puzzle.ringBody);
}

std::vector<std::string> ringTouches(const mjModel* m, const mjData* d, const ExecScene& scene) {
  std::set<std::string> out;
  const int ring = scene.puzzle.ringBody;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist > 0) continue;
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    if (b1 != ring && b2 != ring) continue;
    const int other = b1 == ring ? b2 : b1;
    const char* name = mj_id2name(m, mjOBJ_BODY, other);
    // The table and the floor are world geoms or named bodies; name them, the rest by category.
    const int cat = scene.category[static_cast<size_t>(other)];
    out.insert(cat == kOther && name ? std::string(name) : other == 0 ? std::string("world")
                                                                      : std::string(categoryName(cat)));
  }
  return {out.begin(), out.end()};
}

void Measurements::ringAtSample(const sim::Pose& ring, const plan::Sample& s, int index) {
  const double dp = (ring.p - s.ring.p).norm(), da = sim::angleBetween(ring.q, s.ring.q);
  if (dp > m_.ringDeviation) {
    m_.ringDeviation = dp;
    m_.ringDeviationSample = index;
  }
  if (da > m_.ringDeviationAngle) {
    m_.ringDeviationAngle = da;
    m_.ringDeviationAngleSample = index;
  }
}

Measured Measurements::finish(const Servos& servos, const plan::Plan& p) const {
  Measured r = m_;
  for (const auto& [k, v] : byCategory_)
    r.penetrationByCategory.emplace_back(std::string(categoryName(k.first)) + "-" + categoryName(k.second), v);
  const auto& all = servos.all();
  for (int g = 0; g < 4; ++g) {
    GroupTracking gt;
    gt.group = Servos::kGroupNames[g];
    bool any = false;
    for (size_t k = 0; k < all.size(); ++k) {
      if (all[k].group != g) continue;
      any = true;
      if (gt.worstJoint.empty() || jointMax_[k] > gt.maxError) {
        gt.maxError = jointMax_[k];
        gt.worstJoint = p.joints[static_cast<size_t>(all[k].planIndex)];
        gt.worstTime = jointMaxTime_[k];
      }
    }
    if (!any) continue;
    gt.rmsError = groupN_[g] ? std::sqrt(groupSq_[g] / static_cast<double>(groupN_[g])) : 0.0;
    r.tracking.push_back(gt);
  }
  for (size_t k = 0; k < all.size(); ++k)
    r.jointMaxError.emplace_back(p.joints[static_cast<size_t>(all[k].planIndex)], jointMax_[k]);
  return r;
}

std::vector<std::string> verdict(const Measured& r, const FinalRingError& f, const VerdictLimits& o, const mjModel* m,
                                 const mjData* d) {
  std::vector<std::string> reasons = r.graspFailures;
  if (f.position > o.maxFinalPosition)
    reasons.push_back("final ring position " + fmt("%.2f", f.position * 1e3) + " mm from the goal (max " +
                      fmt("%.2f", o.maxFinalPosition * 1e3) + " mm)");
  if (!f.resting && f.angle > o.maxFinalAngle)
    reasons.push_back("final ring orientation " + fmt("%.4f", f.angle) + " rad from the goal (max " +
                      fmt("%.4f", o.maxFinalAngle) + " rad)");
  if (f.resting && f.split.tilt > o.maxFinalAngle)
    reasons.push_back("final ring tilted " + fmt("%.4f", f.split.tilt) + " rad from the resting goal (max " +
                      fmt("%.4f", o.maxFinalAngle) + " rad)");
  if (f.resting && f.split.twist > o.maxRestTwist)
    reasons.push_back("final ring turned " + fmt("%.4f", f.split.twist) +
                      " rad about its own axis from the resting goal (max " + fmt("%.4f", o.maxRestTwist) + " rad)");
  if (r.maxPenetration > o.maxPenetration)
    reasons.push_back("penetration " + fmt("%.2f", r.maxPenetration * 1e3) + " mm at t = " +
                      fmt("%.3f", r.penetrationTime) + " s: " + r.penetrationPair + " (max " +
                      fmt("%.2f", o.maxPenetration * 1e3) + " mm)");
  if (r.gripPenetration > o.maxGripPenetration)
    reasons.push_back("grip penetration " + fmt("%.2f", r.gripPenetration * 1e3) + " mm at t = " +
                      fmt("%.3f", r.gripPenetrationTime) + " s: " + r.gripPenetrationPair + " (max " +
                      fmt("%.2f", o.maxGripPenetration * 1e3) + " mm)");
  for (const HoldRecord& h : r.holds)
    if (h.maxSlip > o.maxSlip || h.maxSlipAngle > o.maxSlipAngle)
      reasons.push_back("the ring slipped " + fmt("%.2f", h.maxSlip * 1e3) + " mm / " + fmt("%.4f", h.maxSlipAngle) +
                        " rad in the " + h.arm + " hold from t = " + fmt("%.3f", h.tGrasp) + " s (max " +
                        fmt("%.2f", o.maxSlip * 1e3) + " mm / " + fmt("%.4f", o.maxSlipAngle) + " rad)");
  if (f.speed > o.maxFinalSpeed)
    reasons.push_back("the ring still moves at the end: " + fmt("%.2f", f.speed * 1e3) + " mm/s (max " +
                      fmt("%.2f", o.maxFinalSpeed * 1e3) + " mm/s)");
  if (r.ringDeviation > o.maxRingDeviation)
    reasons.push_back("ring " + fmt("%.2f", r.ringDeviation * 1e3) + " mm off the plan's ring path at sample " +
                      std::to_string(r.ringDeviationSample) + " (max " + fmt("%.2f", o.maxRingDeviation * 1e3) +
                      " mm)");
  if (r.ringDeviationAngle > o.maxRingDeviationAngle)
    reasons.push_back("ring " + fmt("%.4f", r.ringDeviationAngle) + " rad off the plan's ring path at sample " +
                      std::to_string(r.ringDeviationAngleSample) + " (max " + fmt("%.4f", o.maxRingDeviationAngle) +
                      " rad)");
  for (int k = 0; k < m->nq; ++k)
    if (!std::isfinite(d->qpos[k])) {
      reasons.push_back("the simulation diverged (non-finite qpos)");
      break;
    }
  return reasons;
}

}  // namespace tangle::exec
