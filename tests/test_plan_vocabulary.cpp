// The plan and report vocabulary (plan/vocabulary.hpp, plan/holding.hpp) and report.json
// (plan/report.hpp): every word maps to one value and back, an unknown word is never a value,
// the holding transitions, and report.json round-trips and rejects what it must.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "plan/holding.hpp"
#include "plan/report.hpp"
#include "plan/vocabulary.hpp"
#include "sim/error.hpp"

using namespace tangle::plan;
using nlohmann::json;

namespace {

template <class E>
void roundTrips(std::initializer_list<E> all) {
  for (E v : all) {
    const auto back = fromName<E>(name(v));
    ASSERT_TRUE(back.has_value()) << name(v);
    EXPECT_EQ(*back, v) << name(v);
    EXPECT_EQ(parseName<E>(name(v), "f", "x"), v);
  }
}

std::string fieldError(const std::function<void()>& f) {
  try {
    f();
  } catch (const tangle::InputError& e) {
    return e.field() + ": " + e.what();
  }
  return "no error";
}

}  // namespace

TEST(Vocabulary, EveryWordRoundTrips) {
  roundTrips({Holder::None, Holder::Right, Holder::Left, Holder::Both});
  roundTrips({Arm::Right, Arm::Left});
  roundTrips({Phase::Approach, Phase::Grasp, Phase::Ring, Phase::Handoff, Phase::Release, Phase::Retreat, Phase::Rest});
  roundTrips({EventType::Grasp, EventType::Release});
  roundTrips({Support::Fixture, Support::Resting});
  roundTrips({Strategy::Lazy, Strategy::Eager});
  roundTrips({FailedPhase::None, FailedPhase::Input, FailedPhase::RingPlanning, FailedPhase::FirstGrasp,
              FailedPhase::GraspSearch, FailedPhase::Handoff, FailedPhase::Retreat, FailedPhase::FinalRelease,
              FailedPhase::TimeLimit, FailedPhase::Resume});
  EXPECT_EQ(name(Holder::Both), "both");
  EXPECT_EQ(name(Phase::Handoff), "handoff");
  EXPECT_EQ(name(FailedPhase::RingPlanning), "ring_planning");
  EXPECT_EQ(name(FailedPhase::None), "");
}

TEST(Vocabulary, UnknownWordsAreNoValue) {
  EXPECT_FALSE(fromName<Holder>("middle"));
  EXPECT_FALSE(fromName<Holder>(""));
  EXPECT_FALSE(fromName<Holder>("Right"));  // case matters: the files write lower case
  EXPECT_FALSE(fromName<Arm>("both"));
  EXPECT_FALSE(fromName<Phase>("dance"));
  EXPECT_FALSE(fromName<Strategy>("fast"));
  EXPECT_EQ(fieldError([] { parseName<Holder>("middle", "plan.json", "samples[3].holder"); }),
            "samples[3].holder: plan.json: samples[3].holder: unknown holder 'middle' (none, right, left, both)");
  EXPECT_EQ(fieldError([] { parseName<EventType>("grab", "p", "events[0].type"); }),
            "events[0].type: p: events[0].type: unknown event type 'grab' (grasp, release)");
  // The empty word is FailedPhase::None, and is left out of the list of words.
  EXPECT_EQ(allNames<FailedPhase>(),
            "input, ring_planning, first_grasp, grasp_search, handoff, retreat, final_release, time_limit, resume");
}

TEST(Holding, GraspsAndReleases) {
  EXPECT_EQ(withArm(Holder::None, Arm::Left, true), Holder::Left);
  EXPECT_EQ(withArm(Holder::Left, Arm::Right, true), Holder::Both);
  EXPECT_EQ(withArm(Holder::Both, Arm::Right, false), Holder::Left);
  EXPECT_EQ(withArm(Holder::Left, Arm::Left, false), Holder::None);
  EXPECT_TRUE(holds(Holder::Both, Arm::Right));
  EXPECT_FALSE(holds(Holder::Left, Arm::Right));
  Hold h;
  h.apply(EventType::Grasp, Arm::Right, 7);
  EXPECT_EQ(h.holder, Holder::Right);
  EXPECT_EQ(h.primary, Arm::Right);
  h.apply(EventType::Grasp, Arm::Left, 12);  // a hand-off starts: the left arm took it last
  EXPECT_EQ(h.holder, Holder::Both);
  EXPECT_EQ(h.primary, Arm::Left);
  EXPECT_EQ(h.graspOf(Arm::Right), 7);
  EXPECT_EQ(h.graspOf(Arm::Left), 12);
  h.apply(EventType::Release, Arm::Right, 7);
  EXPECT_EQ(h.holder, Holder::Left);
  EXPECT_EQ(h.graspOf(Arm::Right), -1);
  EXPECT_EQ(h.primary, Arm::Left);
}

TEST(Report, RoundTripsThroughItsFile) {
  SolveReport r;
  r.success = false;
  r.failure = "ring path: no route";
  r.failedPhase = FailedPhase::RingPlanning;
  r.scenario = "scenarios/takeout.yaml";
  r.problem = "TakeOut";
  r.seed = 42;
  r.strategy = Strategy::Eager;
  r.time = {1.25, 0.5, 0.25, 0.125, 0.0625, 0.03125};
  r.armPlanningCalls = 3;
  r.graspSwitches = 2;
  r.graspsEvaluated = 96;
  r.backtracks = 1;
  r.samples = 1234;
  r.motionSeconds = 17.5;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("tangle_report_" + std::to_string(::getpid()) + ".json")).string();
  writeReport(path, r);
  const SolveReport b = readReport(path);
  std::filesystem::remove(path);
  EXPECT_EQ(reportToJson(b), reportToJson(r));
  EXPECT_EQ(b.failedPhase, FailedPhase::RingPlanning);
  EXPECT_EQ(b.strategy, Strategy::Eager);
  EXPECT_EQ(b.time.setup, 0.03125);
}

TEST(Report, BadReportsNameTheField) {
  SolveReport ok;
  ok.success = true;
  const json good = reportToJson(ok);
  EXPECT_NO_THROW(parseReport(good, "r"));
  auto with = [&](const std::function<void(json&)>& f) {
    json j = good;
    f(j);
    return fieldError([&] { parseReport(j, "r"); });
  };
  EXPECT_NE(with([](json& j) { j["failed_phase"] = "lunch"; }).find("unknown failed phase 'lunch'"), std::string::npos);
  EXPECT_EQ(with([](json& j) { j["failed_phase"] = "handoff"; }).rfind("failed_phase: ", 0), 0u);  // but success
  EXPECT_EQ(with([](json& j) { j["strategy"] = "fast"; }).rfind("strategy: ", 0), 0u);
  EXPECT_EQ(with([](json& j) { j["time"].erase("total"); }).rfind("time.total: ", 0), 0u);
  EXPECT_EQ(with([](json& j) { j["samples"] = -1; }).rfind("samples: ", 0), 0u);
  EXPECT_EQ(with([](json& j) { j["success"] = "yes"; }).rfind("success: ", 0), 0u);
  EXPECT_EQ(with([](json& j) { j["seed"] = 0; }).rfind("seed: ", 0), 0u);
}
