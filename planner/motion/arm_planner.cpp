#include "planner/motion/arm_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <string>

#include "planner/robot/ik.hpp"

namespace tangle::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

double sweep(const ArmQ& a, const ArmQ& b) {
  double s = 0;
  for (int i = 0; i < 7; ++i) s += kLever[i] * std::abs(a[i] - b[i]);
  return s;
}

namespace {

using Clock = std::chrono::steady_clock;

ArmQ toArm(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  ArmQ q{};
  for (int i = 0; i < 7; ++i) q[i] = v->values[i];
  return q;
}

void fromArm(const ArmQ& q, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < 7; ++i) v->values[i] = q[i];
}

int motionSteps(const ArmQ& a, const ArmQ& b, double sweepStep) {
  return std::max(1, static_cast<int>(std::ceil(sweep(a, b) / sweepStep)));
}

double maxStep(const ArmQ& a, const ArmQ& b) {
  double m = 0;
  for (int i = 0; i < 7; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

ArmQ lerp(const ArmQ& a, const ArmQ& b, double t) {
  ArmQ q{};
  for (int i = 0; i < 7; ++i) q[i] = a[i] + t * (b[i] - a[i]);
  return q;
}

// Checks every kTransitSweepStep of sweep (see arm_planner.hpp for why that is enough).
class ArmMotionValidator : public ob::MotionValidator {
 public:
  ArmMotionValidator(const ob::SpaceInformationPtr& si) : ob::MotionValidator(si) {}
  // The same states as the sequential check, visited coarse to fine (the end first, then
  // halving the gaps): most motions RRTConnect and the shortcutter try collide, and a collision
  // in the middle is found after a few checks instead of half of them.
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const ArmQ a = toArm(s1), b = toArm(s2);
    const int n = motionSteps(a, b, kTransitSweepStep);
    ob::State* tmp = si_->allocState();
    auto validAt = [&](int i) {
      fromArm(lerp(a, b, static_cast<double>(i) / n), tmp);
      return si_->isValid(tmp);
    };
    bool ok = validAt(n);
    for (int stride = std::bit_ceil(static_cast<unsigned>(n)) / 2; ok && stride >= 1; stride /= 2)
      for (int i = stride; i < n && ok; i += 2 * stride) ok = validAt(i);
    si_->freeState(tmp);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const ArmQ a = toArm(s1), b = toArm(s2);
    const int n = motionSteps(a, b, kTransitSweepStep);
    ob::State* tmp = si_->allocState();
    for (int i = 1; i <= n; ++i) {
      fromArm(lerp(a, b, static_cast<double>(i) / n), tmp);
      if (!si_->isValid(tmp)) {
        last.second = static_cast<double>(i - 1) / n;
        if (last.first) fromArm(lerp(a, b, last.second), last.first);
        si_->freeState(tmp);
        ++invalid_;
        return false;
      }
    }
    si_->freeState(tmp);
    ++valid_;
    return true;
  }
};

// Each arm plan and each simplification draws from its own stream, seeded by the caller, so
// it depends on its seed alone, not on how many OMPL generators the process made before it
// (which threads and call order would change).
std::uint32_t fold(std::uint64_t seed) { return static_cast<std::uint32_t>(seed ^ (seed >> 32)); }

class SeededArmSampler : public ob::RealVectorStateSampler {
 public:
  SeededArmSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(fold(seed));
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint64_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(fold(seed));
  }
};

// Are states 1..n-1 of a line (consecutive ones within kFineSweepStep of sweep) all clear by
// the follow clearance? The answer of fine-checking each in turn, found with fewer checks:
// first a few fine checks coarse to fine (a blocked line, the usual case for a rejected
// candidate, fails there), then transit checks every kCoverSweep of sweep: between two states
// clear by the transit clearance and at most kCoverSweep apart no point comes closer to
// anything than kTransitClearance - kCoverSweep / 2 = kFollowClearance, so every state between
// them passes the fine check; only the states not covered so (near the ring and the card) are
// fine-checked, again coarse to fine.
template <class Fine, class Transit>
bool coverLine(const std::vector<ArmQ>& line, const Fine& fine, const Transit& transit) {
  const size_t last = line.size() - 1;
  if (last == 0) return true;
  std::vector<size_t> order{last};  // the end, then halving the gaps
  for (size_t stride = std::bit_ceil(last) / 2; stride >= 1; stride /= 2)
    for (size_t j = stride; j < last; j += 2 * stride) order.push_back(j);
  std::vector<char> known(line.size(), 0);
  size_t k = 0;
  for (; k < order.size() && k < kLineProbes; ++k) {
    if (!fine(order[k])) return false;
    known[order[k]] = 1;
  }
  // Anchors from state 1 on, each as far from the previous as kCoverSweep allows, the end last.
  std::vector<size_t> anchors{1};
  double since = 0;
  for (size_t j = 2; j <= last; ++j) {
    const double step = sweep(line[j - 1], line[j]);
    if (since + step > kCoverSweep && anchors.back() != j - 1) {
      anchors.push_back(j - 1);
      since = 0;
    }
    since += step;
    if (since > kCoverSweep) {  // one substep longer than kCoverSweep: nothing to cover across it
      anchors.push_back(j);
      since = 0;
    }
  }
  if (anchors.back() != last) anchors.push_back(last);
  std::vector<char> clear(anchors.size());
  for (size_t a = 0; a < anchors.size(); ++a) clear[a] = transit(anchors[a]);
  for (size_t a = 0; a < anchors.size(); ++a) {
    if (!clear[a]) continue;
    known[anchors[a]] = 1;
    if (a + 1 < anchors.size() && clear[a + 1])
      for (size_t j = anchors[a]; j <= anchors[a + 1]; ++j) known[j] = 1;
  }
  for (; k < order.size(); ++k)
    if (!known[order[k]] && !fine(order[k])) return false;
  return true;
}

}  // namespace

namespace {

// The arm's joint space around `start` (continuous joints in a window of +-pi around their
// start value) with the scene of `state` for validity.
ob::SpaceInformationPtr armSpace(const ManipWorld& w, Arm side, const std::vector<double>& state, const ArmQ& start,
                                 std::uint64_t seed) {
  const ArmInfo& arm = w.robot().arm(side);
  auto space = std::make_shared<ob::RealVectorStateSpace>(7);
  ob::RealVectorBounds bounds(7);
  for (int i = 0; i < 7; ++i) {
    if (arm.continuous[i]) {
      bounds.setLow(i, start[i] - M_PI);
      bounds.setHigh(i, start[i] + M_PI);
    } else {
      bounds.setLow(i, arm.lower[i]);
      bounds.setHigh(i, arm.upper[i]);
    }
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* sp) { return std::make_shared<SeededArmSampler>(sp, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&w, state, side](const ob::State* s) {
    std::vector<double> q = state;
    w.robot().setArm(q, side, toArm(s));
    return w.checkTransit(q, side).valid;
  });
  si->setMotionValidator(std::make_shared<ArmMotionValidator>(si));
  si->setup();
  return si;
}

// Waypoints -> the densified path (consecutive configurations within kTransitSweepStep of sweep
// and plan::kMaxJointStep per joint).
std::vector<ArmQ> densify(const std::vector<ArmQ>& way) {
  std::vector<ArmQ> out{way.front()};
  for (size_t i = 0; i + 1 < way.size(); ++i) {
    const int n = std::max(motionSteps(way[i], way[i + 1], kTransitSweepStep),
                           static_cast<int>(std::ceil(maxStep(way[i], way[i + 1]) / plan::kMaxJointStep)));
    for (int k = 1; k <= n; ++k) out.push_back(lerp(way[i], way[i + 1], static_cast<double>(k) / n));
  }
  return out;
}

}  // namespace

ArmPlan planArmMotion(const ManipWorld& w, Arm side, const std::vector<double>& state, const ArmQ& start,
                      const ArmQ& goalIn, const ob::PlannerTerminationCondition& ptc, std::uint64_t seed) {
  ArmPlan out;
  const auto t0 = Clock::now();
  const ArmInfo& arm = w.robot().arm(side);
  ArmQ goal = goalIn;
  for (int i = 0; i < 7; ++i)
    if (arm.continuous[i]) goal[i] = start[i] + std::remainder(goal[i] - start[i], 2 * M_PI);
  const ob::SpaceInformationPtr si = armSpace(w, side, state, start, seed);
  const auto space = si->getStateSpace();
  ob::ScopedState<> a(space), b(space);
  fromArm(start, a.get());
  fromArm(goal, b.get());
  if (!si->isValid(a.get())) {
    out.why = "arm start configuration collides";
    return out;
  }
  if (!si->isValid(b.get())) {
    out.why = "arm goal configuration collides";
    return out;
  }
  std::vector<ArmQ> way;
  if (si->checkMotion(a.get(), b.get())) {
    way = {start, goal};
  } else {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(a, b);
    auto planner = std::make_shared<og::RRTConnect>(si);
    planner->setRange(0.5);
    planner->setProblemDefinition(pdef);
    planner->setup();
    unsigned iterations = 0;
    const ob::PlannerTerminationCondition capped([&] { return ptc() || ++iterations > kArmPlanIterations; });
    const auto status = planner->solve(capped);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      out.why = ptc ? "time limit reached while planning the arm"
                    : "RRTConnect found no arm path in " + std::to_string(kArmPlanIterations) + " iterations";
      out.planSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
      return out;
    }
    out.planSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (size_t i = 0; i < path->getStateCount(); ++i) way.push_back(toArm(path->getState(i)));
  }
  out.waypoints = way;
  out.path = densify(way);
  out.ok = true;
  if (out.planSeconds == 0) out.planSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

ArmPlan simplifyArmMotion(const ManipWorld& w, Arm side, const std::vector<double>& state,
                          const std::vector<ArmQ>& waypoints, std::uint64_t seed) {
  ArmPlan out;
  out.ok = true;
  out.waypoints = waypoints;
  if (waypoints.size() > 2) {
    const ob::SpaceInformationPtr si = armSpace(w, side, state, waypoints.front(), seed);
    og::PathGeometric path(si);
    ob::State* tmp = si->allocState();
    for (const ArmQ& q : waypoints) {
      fromArm(q, tmp);
      path.append(tmp);
    }
    si->freeState(tmp);
    SeededSimplifier simplifier(si, seed);
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    out.waypoints.clear();
    for (size_t i = 0; i < path.getStateCount(); ++i) out.waypoints.push_back(toArm(path.getState(i)));
  }
  out.path = densify(out.waypoints);
  return out;
}

std::vector<ArmQ> toolLine(const ManipWorld& w, mjData* d, Arm side, std::vector<double> state,
                           const Eigen::Vector3d& dir, double minDist, double maxDist, bool touchRing) {
  const mjModel* m = w.model();
  const ArmInfo& arm = w.robot().arm(side);
  mju_copy(d->qpos, state.data(), m->nq);
  mj_kinematics(m, d);
  const sim::Pose from = toolPose(d, arm);
  constexpr double kStep = 0.001;  // IK every mm; the sweep check subdivides in joint space
  std::vector<ArmQ> out{w.robot().getArm(state, side)};
  IkOptions o;
  o.maxIterations = 30;
  // Tool step i by IK, seeded from the last state; its joint-space substeps appended to `out`.
  auto extend = [&](int i) {
    sim::Pose target = from;
    target.p = from.p + from.q * (dir * (i * kStep));
    mju_copy(d->qpos, state.data(), m->nq);
    if (!solveIk(d, arm, target, o).converged) return false;
    ArmQ q{};
    for (int k = 0; k < 7; ++k) q[k] = d->qpos[arm.qposAdr[k]];
    if (maxStep(q, out.back()) > plan::kMaxJointStep) return false;
    // Joint-space substeps when the arm sweeps more than the fine step for this tool step.
    const ArmQ prev = out.back();
    const int n = motionSteps(prev, q, kFineSweepStep);
    for (int k = 1; k <= n; ++k) out.push_back(lerp(prev, q, static_cast<double>(k) / n));
    w.robot().setArm(state, side, out.back());
    return true;
  };
  auto valid = [&](size_t j, bool fine) {
    std::vector<double> s = state;
    w.robot().setArm(s, side, out[j]);
    return w.checkTransit(s, side, touchRing, fine).valid;
  };
  // The first minDist has no way out before its end, so it is found whole by IK first.
  int i = 1;
  for (;; ++i) {
    if (i * kStep > maxDist + 1e-12 || !extend(i)) return {};
    if (i * kStep >= minDist - 1e-12) break;
  }
  if (!coverLine(out, [&](size_t j) { return valid(j, true); }, [&](size_t j) { return valid(j, false); }))
    return {};
  if (valid(out.size() - 1, false)) return out;
  ++i;
  // Beyond minDist: on until a state is clear by the transit clearance, each step checked in turn.
  for (; i * kStep <= maxDist + 1e-12; ++i) {
    const size_t before = out.size();
    if (!extend(i)) return {};
    for (size_t j = before; j < out.size(); ++j)
      if (!valid(j, true)) return {};
    if (w.checkTransit(state, side, touchRing, false).valid) return out;
  }
  return {};
}

}  // namespace tangle::planner
