// Collision checks per second on the object-only model and the full robot scene
// (Google Benchmark; run with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "sim/collision.hpp"
#include "sim/pose.hpp"
#include "sim/world.hpp"

namespace {

using tangle::sim::CollisionChecker;

// Ring poses scattered around the card: about half collide, so both code paths are timed.
std::vector<std::vector<double>> ringStates(const mjModel* m, int count) {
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
    out.push_back(std::move(q));
  }
  return out;
}

// One model and one checker shared by every benchmark thread, as the planners share them.
struct Fixture {
  explicit Fixture(const char* model)
      : m(tangle::sim::loadModel(tangle::sim::sourcePath(model))),
        states(ringStates(m.get(), 1024)),
        checker(m.get()) {}
  tangle::sim::ModelPtr m;
  std::vector<std::vector<double>> states;
  CollisionChecker checker;
};

void runChecks(benchmark::State& state, const Fixture& f) {
  size_t i = static_cast<size_t>(state.thread_index()) * 97, valid = 0;
  for (auto _ : state) valid += f.checker.isValid(f.states[i++ & 1023]);
  state.counters["checks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["valid_fraction"] = benchmark::Counter(
      static_cast<double>(valid) / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations())),
      benchmark::Counter::kAvgThreads);
}

void BM_ObjectOnly(benchmark::State& s) {
  static const Fixture f("models/puzzle/ring_card.xml");
  runChecks(s, f);
}
void BM_FullScene(benchmark::State& s) {
  static const Fixture f("models/scene.xml");
  runChecks(s, f);
}

BENCHMARK(BM_ObjectOnly)->UseRealTime()->Threads(1)->Threads(2);
BENCHMARK(BM_FullScene)->UseRealTime()->Threads(1)->Threads(2);

}  // namespace

BENCHMARK_MAIN();
