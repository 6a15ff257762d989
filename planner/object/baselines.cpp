#include "planner/object/baselines.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/ObstacleBasedValidStateSampler.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>

namespace tangle::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

const std::vector<std::string>& baselinePlanners() {
  static const std::vector<std::string> names{"RRTConnect", "PRM", "LazyPRM", "BITstar", "KPIECE1"};
  return names;
}

const std::vector<std::string>& baselineSamplers() {
  static const std::vector<std::string> names{"uniform", "bridge", "obstacle"};
  return names;
}

std::uint32_t seedOmplOnce(std::uint64_t seed) {
  static std::once_flag once;
  static std::uint32_t inForce = 0;
  std::call_once(once, [seed] {
    inForce = static_cast<std::uint32_t>(seed % 0xFFFFFFFFu);
    if (inForce == 0) inForce = 1;  // OMPL rejects 0
    ompl::RNG::setSeed(inForce);
  });
  return inForce;
}

namespace {

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The run's own seed sequence for every component state sampler allocated during the run.
struct SeedSource {
  std::mutex m;
  std::mt19937_64 gen;
  std::uint32_t next() {
    std::lock_guard<std::mutex> lock(m);
    return std::uniform_int_distribution<std::uint32_t>(1, 0x7FFFFFFF)(gen);
  }
};

template <class Base>
class SeededSampler : public Base {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : Base(space) { this->rng_.setLocalSeed(seed); }
};

// Past the deadline every answer is "invalid", immediately.
class DeadlineMotionValidator : public ob::MotionValidator {
 public:
  DeadlineMotionValidator(ob::SpaceInformation* si, ob::MotionValidatorPtr inner, Clock::time_point deadline)
      : ob::MotionValidator(si), inner_(std::move(inner)), deadline_(deadline) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (Clock::now() >= deadline_) return false;
    return inner_->checkMotion(s1, s2);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& lastValid) const override {
    if (Clock::now() >= deadline_) {
      if (lastValid.first) si_->copyState(lastValid.first, s1);
      lastValid.second = 0;
      return false;
    }
    return inner_->checkMotion(s1, s2, lastValid);
  }

 private:
  ob::MotionValidatorPtr inner_;
  Clock::time_point deadline_;
};

// Path length, and any path satisfies it: the optimising planners stop at their first solution.
// Informed sampling is rejection sampling from our seeded uniform sampler (with no solution yet
// it accepts every sample). OMPL 1.5's direct informed sampler, BIT*'s default, never returned
// on CenterHook (start and goal share their position: the prolate hyperspheroid's foci coincide)
// and it samples in a loop that ignores the termination condition.
class FirstSolutionObjective : public ob::PathLengthOptimizationObjective {
 public:
  explicit FirstSolutionObjective(const ob::SpaceInformationPtr& si) : ob::PathLengthOptimizationObjective(si) {
    setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  }
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int maxCalls) const override {
    return std::make_shared<ob::RejectionInfSampler>(pdef, maxCalls);
  }
};

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "LazyPRM") return std::make_shared<og::LazyPRM>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  if (name == "BITstar") {
    // OMPL 1.5 defaults to the k-nearest variant, which must be named kBITstar.
    auto p = std::make_shared<og::BITstar>(si, "kBITstar");
    p->setStopOnSolnImprovement(true);  // time to the first solution, like the others
    return p;
  }
  return nullptr;
}

}  // namespace

BaselineRun runBaseline(std::shared_ptr<const RingWorld> world, const sim::Pose& start, const sim::Pose& goal,
                        const BaselineOptions& o) {
  const auto& planners = baselinePlanners();
  const auto& samplers = baselineSamplers();
  if (std::find(planners.begin(), planners.end(), o.planner) == planners.end())
    throw std::invalid_argument("unknown planner '" + o.planner + "' (RRTConnect, PRM, LazyPRM, BITstar, KPIECE1)");
  if (std::find(samplers.begin(), samplers.end(), o.sampler) == samplers.end())
    throw std::invalid_argument("unknown sampler '" + o.sampler + "' (uniform, bridge, obstacle)");
  if (!(o.timeLimit > 0)) throw std::invalid_argument("the time limit must be positive");
  seedOmplOnce(o.seed);

  BaselineRun run;
  run.planner = o.planner;
  run.sampler = o.sampler;
  run.seed = o.seed;
  const long checks0 = world->checks();

  const ob::SpaceInformationPtr si = makeRingSpaceInformation(world, o.params);
  // Seed the component samplers (R^3, SO(3)): every sampler of the SE(3) space is built from them.
  auto seeds = std::make_shared<SeedSource>();
  seeds->gen.seed(o.seed);
  const auto* se3 = si->getStateSpace()->as<ob::CompoundStateSpace>();
  se3->getSubspace(0)->setStateSamplerAllocator([seeds](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler<ob::RealVectorStateSampler>>(s, seeds->next());
  });
  se3->getSubspace(1)->setStateSamplerAllocator([seeds](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler<ob::SO3StateSampler>>(s, seeds->next());
  });
  auto validSamplers = std::make_shared<std::atomic<int>>(0);
  const std::string kind = o.sampler;
  si->setValidStateSamplerAllocator([kind, validSamplers](const ob::SpaceInformation* s) -> ob::ValidStateSamplerPtr {
    ++*validSamplers;
    if (kind == "bridge") return std::make_shared<ob::BridgeTestValidStateSampler>(s);
    if (kind == "obstacle") return std::make_shared<ob::ObstacleBasedValidStateSampler>(s);
    return std::make_shared<ob::UniformValidStateSampler>(s);
  });

  // The clock starts here: planner construction, setup and solve all count.
  const auto t0 = Clock::now();
  const double cpu0 = processCpuSeconds();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeLimit));
  // Only motions are cut off at the deadline, not states: BIT*'s batch sampling loops until it
  // has enough VALID samples without looking at its condition, so "every state invalid" would
  // hang it (measured: a 30 s run never returned).
  si->setMotionValidator(std::make_shared<DeadlineMotionValidator>(si.get(), si->getMotionValidator(), deadline));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  poseToState(start, s.get());
  poseToState(goal, g.get());
  pdef->setStartAndGoalStates(s, g);
  pdef->setOptimizationObjective(std::make_shared<FirstSolutionObjective>(si));

  const ob::PlannerPtr planner = makePlanner(o.planner, si);
  planner->setProblemDefinition(pdef);
  const ob::PlannerTerminationCondition ptc([deadline] { return Clock::now() >= deadline; });
  ob::PlannerStatus status;
  if (!ptc) {
    planner->setup();
    status = planner->solve(ptc);
  } else {
    status = ob::PlannerStatus::TIMEOUT;
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  run.cpuSeconds = processCpuSeconds() - cpu0;
  run.overran = run.seconds > o.timeLimit + 0.05;
  run.status = status.asString();
  run.exact = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  run.validSamplersAllocated = validSamplers->load();

  if (run.exact) {
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) run.path.push_back(stateToPose(path->getState(i)));
    // Re-check independently of the planner: ends, every pose, every edge.
    const double radius = world->ringRadius();
    bool ok = run.path.size() >= 2 && ringTravel(run.path.front(), start, radius) < 1e-9 &&
              ringTravel(run.path.back(), goal, radius) < 1e-9;
    for (const auto& p : run.path) ok = ok && world->isValid(p);
    for (size_t i = 0; ok && i + 1 < run.path.size(); ++i)
      ok = checkRingMotion(*world, run.path[i], run.path[i + 1], o.params.resolution);
    run.verified = ok;
    if (!ok) run.status = "path rejected by checkRingMotion";
  }
  if (run.overran && run.exact) run.status += " (after the time limit)";
  run.solved = run.exact && run.verified && !run.overran;
  run.collisionChecks = world->checks() - checks0;
  planner->clear();
  return run;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

RunSummary summarize(const std::vector<double>& seconds, const std::vector<bool>& solved) {
  RunSummary s;
  s.runs = static_cast<int>(seconds.size());
  std::vector<double> ok;
  for (size_t i = 0; i < seconds.size(); ++i)
    if (i < solved.size() && solved[i]) ok.push_back(seconds[i]);
  s.successes = static_cast<int>(ok.size());
  s.successRate = s.runs ? static_cast<double>(s.successes) / s.runs : 0;
  s.medianSuccessSeconds = median(ok);
  s.medianSeconds = median(seconds);
  return s;
}

}  // namespace tangle::planner
