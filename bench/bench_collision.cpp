// Collision checks per second on the object-only model and the full robot scene
// (Google Benchmark; run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true).
//
// Each case comes three ways on the same states, so before/after is one run on one machine:
//   .../isValid   CollisionChecker::isValid (the checker's driver, stops at the first offending
//                 contact) — what the planners' validity checks cost;
//   .../check     CollisionChecker::check (driver, the full CheckResult: count, deepest pair);
//   .../mujoco    CollisionChecker::checkWithMujoco: mj_kinematics + mj_collision with the OBB
//                 prefilter, the checker's pipeline before the driver.
// Cases: ObjectOnly (ring_card.xml, the ring moves: level 1), FullScene (PR2 at home, the ring
// moves), FullSceneArms (both arms and the ring move between consecutive checks, so nothing the
// driver keeps from the previous check can be reused: level 2's kind of state, at its worst).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "sim/collision.hpp"
#include "sim/pose.hpp"
#include "sim/world.hpp"

namespace {

using tangle::sim::CollisionChecker;

// Ring poses scattered around the card: about half collide, so both code paths are timed. With
// `arms`, every hinge of the robot also takes a random value in its range (most such states
// collide: the arms fold into each other and the torso).
std::vector<std::vector<double>> makeStates(const mjModel* m, int count, bool arms) {
  tangle::sim::DataPtr d = tangle::sim::makeData(m);
  // The robot scene's qpos0 has the arms straight through the card: start from its home pose.
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  if (home >= 0) mj_resetDataKeyframe(m, d.get(), home);
  mj_forward(m, d.get());
  const int card = mj_name2id(m, mjOBJ_BODY, "card");
  const int ringJoint = mj_name2id(m, mjOBJ_JOINT, "ring_free");
  const int adr = m->jnt_qposadr[ringJoint];
  const tangle::sim::Pose cardPose = tangle::sim::Pose::fromMujoco(d->xpos + 3 * card, d->xquat + 4 * card);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::vector<double>> out;
  for (int i = 0; i < count; ++i) {
    std::vector<double> q(d->qpos, d->qpos + m->nq);
    tangle::sim::Pose local;
    local.p = Eigen::Vector3d(0.2 * u(rng), 0.15 * u(rng), 0.08 * u(rng));
    local.q = Eigen::Quaterniond::UnitRandom();
    (cardPose * local).toMujoco(&q[adr], &q[adr + 3]);
    for (int j = 0; arms && j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
      const double lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
      q[m->jnt_qposadr[j]] = lo + (hi - lo) * 0.5 * (1 + u(rng));
    }
    out.push_back(std::move(q));
  }
  return out;
}

// One model and one checker shared by every benchmark thread, as the planners share them. One
// check when built, so the checker's first mjData (made once per thread) is not timed.
struct Fixture {
  Fixture(const char* model, bool arms)
      : m(tangle::sim::loadModel(tangle::sim::sourcePath(model))), states(makeStates(m.get(), 1024, arms)), checker(m.get()) {
    checker.check(states[0]);
  }
  tangle::sim::ModelPtr m;
  std::vector<std::vector<double>> states;
  CollisionChecker checker;
};

enum class Way { IsValid, Check, Mujoco };

void runChecks(benchmark::State& state, const Fixture& f, Way way) {
  size_t i = static_cast<size_t>(state.thread_index()) * 97, valid = 0;
  for (auto _ : state) {
    const std::vector<double>& q = f.states[i++ & 1023];
    valid += way == Way::IsValid ? f.checker.isValid(q)
             : way == Way::Check ? f.checker.check(q).valid
                                 : f.checker.checkWithMujoco(q).valid;
  }
  state.counters["checks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["valid_fraction"] = benchmark::Counter(
      static_cast<double>(valid) / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations())),
      benchmark::Counter::kAvgThreads);
}

const Fixture& objectOnly() {
  static const Fixture f("models/puzzle/ring_card.xml", false);
  return f;
}
const Fixture& fullScene() {
  static const Fixture f("models/scene.xml", false);
  return f;
}
const Fixture& fullSceneArms() {
  static const Fixture f("models/scene.xml", true);
  return f;
}

void BM_ObjectOnly(benchmark::State& s, Way w) { runChecks(s, objectOnly(), w); }
void BM_FullScene(benchmark::State& s, Way w) { runChecks(s, fullScene(), w); }
void BM_FullSceneArms(benchmark::State& s, Way w) { runChecks(s, fullSceneArms(), w); }

#define TANGLE_BENCH_WAYS(fn)                                                           \
  BENCHMARK_CAPTURE(fn, isValid, Way::IsValid)->UseRealTime()->Threads(1)->Threads(2); \
  BENCHMARK_CAPTURE(fn, check, Way::Check)->UseRealTime()->Threads(1)->Threads(2);     \
  BENCHMARK_CAPTURE(fn, mujoco, Way::Mujoco)->UseRealTime()->Threads(1)->Threads(2)

TANGLE_BENCH_WAYS(BM_ObjectOnly);
TANGLE_BENCH_WAYS(BM_FullScene);
TANGLE_BENCH_WAYS(BM_FullSceneArms);

}  // namespace

BENCHMARK_MAIN();
