// Real supports (issue 13 item 3, docs/physics.md "Supports"): a resting end is settled by
// physics before planning, the plan lifts the ring off its settled start and lets it down above
// its settled goal. Each plan is re-checked by the test-side validator (tests/plan_validator.hpp)
// at zero tolerance, so the ring-support contact of the lift passes only under the lift's own
// declared rule, and played in physics by `tangle solve --execute`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/plan_validator.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string src(const std::string& rel) { return std::string(TANGLE_SOURCE_DIR) + "/" + rel; }

fs::path tmpDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tangle_supports_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// Exit code of `tangle solve SCENARIO ARGS --out OUT`; its output in `log`.
int solve(const std::string& scenario, const std::string& args, const fs::path& out, std::string& log) {
  const std::string logFile = out.string() + ".log";
  const std::string cmd = std::string(TANGLE_BINARY) + " solve " + scenario + " " + args + " --out " + out.string() +
                          " > " + logFile + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream f(logFile);
  log.assign((std::istreambuf_iterator<char>(f)), {});
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

json readJson(const fs::path& p) { return json::parse(std::ifstream(p)); }

Eigen::Vector3d pos(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

bool takeoutTopology(int a0, int b0, int a1, int b1) { return testutil::topologyOf("takeout", a0, b0, a1, b1); }

}  // namespace

TEST(Supports, ASettledHookedStartIsPlannedFromAndExecuted) {
  const fs::path out = tmpDir("start");
  std::string log;
  ASSERT_EQ(solve(src("scenarios/takeout.yaml"), "--seed 1 --support real,fixture --execute", out, log), 0) << log;
  const json plan = readJson(out / "plan.json"), report = readJson(out / "report.json");
  const json exe = readJson(out / "execution.json");
  // Physics put the ring on the rim: far below the scenario's pose, and the plan starts there.
  const json& st = report.at("supports").at("start");
  EXPECT_GT(st.at("drop_m").get<double>(), 0.03);
  EXPECT_EQ(st.at("support"), "card");
  EXPECT_LT((pos(plan.at("start_ring")) - pos(st.at("settled"))).norm(), 1e-9);
  EXPECT_EQ(plan.at("start_support"), "resting");
  ASSERT_EQ(plan.at("support_contacts").size(), 1u);
  const json& lift = plan["support_contacts"][0];
  EXPECT_EQ(lift.at("segment"), "lift");
  EXPECT_GT(lift.at("to").get<int>(), 0);
  // The validator at zero tolerance: the lift's contact is allowed only by its declared rule.
  const auto r = plancheck::validate(out.string(), takeoutTopology, 0.0);
  EXPECT_TRUE(r.ok) << r.summary();
  json stripped = plan;
  stripped.erase("support_contacts");
  std::ofstream(out / "plan.json") << stripped.dump();
  const auto without = plancheck::validate(out.string(), takeoutTopology, 0.0);
  EXPECT_FALSE(without.ok) << "the settled start touches the card; without the lift rule that must fail";
  // Physics: the run passes, the ring started on the card with no fixture.
  EXPECT_TRUE(exe.at("passed").get<bool>()) << exe.at("reasons").dump();
  EXPECT_EQ(exe["support"]["start"]["planned"], "resting");
  EXPECT_FALSE(exe["support"]["start"]["fixture"].get<bool>());
  EXPECT_EQ(exe["support"]["start"]["touching"], json::array({"card"}));
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Supports, AFreeGoalEndsRestingOnTheSurface) {
  const fs::path out = tmpDir("table");
  std::string log;
  ASSERT_EQ(solve(src("scenarios/takeout-table.yaml"), "--seed 1 --execute", out, log), 0) << log;
  const json plan = readJson(out / "plan.json"), exe = readJson(out / "execution.json");
  const auto r = plancheck::validate(out.string(), takeoutTopology, 0.0);
  EXPECT_TRUE(r.ok) << r.summary();
  const json& drop = plan.at("support_contacts").back();
  EXPECT_EQ(drop.at("segment"), "drop");
  EXPECT_EQ(drop.at("support"), "table");
  EXPECT_TRUE(exe.at("passed").get<bool>()) << exe.at("reasons").dump();
  // At rest on the table, where physics settled it at planning time.
  EXPECT_EQ(exe["support"]["goal"]["planned"], "resting");
  EXPECT_FALSE(exe["support"]["goal"]["fixture"].get<bool>());
  EXPECT_EQ(exe["support"]["goal"]["touching"], json::array({"table"}));
  const json& fin = exe.at("final_ring");
  EXPECT_LT(fin.at("speed_m_s").get<double>(), 0.001);
  EXPECT_LT((pos(fin.at("pose")) - pos(drop.at("settled"))).norm(), 0.005);
  EXPECT_LT((pos(fin.at("goal")) - pos(drop.at("settled"))).norm(), 1e-9);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Supports, NothingUnderTheGoalIsAnInputError) {
  const fs::path out = tmpDir("floor");
  std::string log;
  EXPECT_EQ(solve(src("scenarios/takeout.yaml"), "--support real", out, log), 2) << log;
  EXPECT_NE(log.find("ring.goal"), std::string::npos) << log;
  EXPECT_NE(log.find("under it to rest on: falls"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_EQ(solve(src("scenarios/takeout.yaml"), "--support floating", out, log), 2) << log;
  EXPECT_NE(log.find("--support"), std::string::npos) << log;
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Supports, ScenarioSupportWordIsChecked) {
  const fs::path dir = tmpDir("yaml");
  fs::create_directories(dir);
  std::ifstream in(src("scenarios/takeout.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string key = "  start_support: fixture\n";
  text.replace(text.find(key), key.size(), "  support: hovering\n");
  for (const char* rel : {"../models/", "roadmaps/"})
    for (size_t at = text.find(rel); at != std::string::npos; at = text.find(rel, at + 1)) {
      const std::string abs = src(std::string("scenarios/") + rel);
      text.replace(at, std::string(rel).size(), abs);
      at += abs.size();
    }
  std::ofstream(dir / "bad.yaml") << text;
  std::string log;
  EXPECT_EQ(solve((dir / "bad.yaml").string(), "", dir / "out", log), 2) << log;
  EXPECT_NE(log.find("ring.support"), std::string::npos) << log;
  EXPECT_NE(log.find("hovering"), std::string::npos) << log;
  fs::remove_all(dir);
}

// CenterHook's settled start is wedged between the bridge and the holes' lower edges (turned
// 1.13 rad as it fell): no translation and no way back along its fall clears it, a small turn
// with a translation does (docs/physics.md). The ring then lies nearly flush against the card on
// its +z face: only an aligned grasp from its other face reaches it (grasp set `faces`, the
// default for a resting end), and with the paper's set the solve finds no first grasp.
TEST(Supports, AWedgedStartIsFreedByATurnAndReachedFromItsOtherFace) {
  const fs::path out = tmpDir("wedged");
  std::string log;
  ASSERT_EQ(solve(src("scenarios/centerhook.yaml"), "--seed 1 --support real,fixture --execute", out, log), 0) << log;
  const json report = readJson(out / "report.json"), plan = readJson(out / "plan.json");
  const json& st = report.at("supports").at("start");
  EXPECT_GT(st.at("turned_rad").get<double>(), 1.0);
  const json& settled = st.at("settled");
  const json& free = st.at("free");
  const Eigen::Quaterniond qs(settled[3].get<double>(), settled[4].get<double>(), settled[5].get<double>(),
                              settled[6].get<double>());
  const Eigen::Quaterniond qf(free[3].get<double>(), free[4].get<double>(), free[5].get<double>(), free[6].get<double>());
  const double turn = qs.angularDistance(qf);
  EXPECT_GT(turn, 0.01);
  EXPECT_LT(turn, 0.3 + 1e-6);
  EXPECT_GT(st.at("lift_m").get<double>(), 0.0);
  EXPECT_LT((pos(free) - pos(settled)).norm(), 0.04 + 1e-6);
  EXPECT_EQ(report.at("grasp_set"), "faces");
  // The first grasp: aligned and flipped (id = position * 4 + 2 + 1), i.e. from the other face.
  int first = -1;
  for (const json& e : plan.at("events"))
    if (e.at("type") == "grasp") {
      first = e.at("grasp").get<int>();
      break;
    }
  EXPECT_EQ(first % 4, 3) << "first grasp " << first;
  const auto r = plancheck::validate(out.string(), [](int a0, int b0, int a1, int b1) {
    return testutil::topologyOf("centerhook", a0, b0, a1, b1);
  }, 0.0);
  EXPECT_TRUE(r.ok) << r.summary();
  const json exe = readJson(out / "execution.json");
  EXPECT_TRUE(exe.at("passed").get<bool>()) << exe.at("reasons").dump();
  EXPECT_EQ(exe["support"]["start"]["planned"], "resting");
  // The paper's set (flipped = the other wrist roll) cannot reach the ring there.
  const fs::path paper = tmpDir("wedged_paper");
  EXPECT_EQ(solve(src("scenarios/centerhook.yaml"), "--seed 1 --support real,fixture --grasps paper", paper, log), 1)
      << log;
  EXPECT_EQ(readJson(paper / "report.json").at("failed_phase"), "first_grasp") << log;
  if (!HasFailure()) {
    for (const fs::path& d : {out, paper}) {
      fs::remove_all(d);
      fs::remove(d.string() + ".log");
    }
  }
}

// TakeOut seed 2 from its settled start, the ring slipped 6 mm along the tube in the hand during
// the lift (t = 4.40 s; the lift ends at 4.41 s of plan time): the executor replans from a ring
// still touching the card. (On the soft card the grip's own centring put it 4.1 mm off there; the
// stiff card no longer does, hence the disturbance.) The replan lifts the rest of the way to the
// same free pose under the lift's rule; the spliced plan's lift mark runs on into it, and the
// validator re-checks the spliced plan at zero tolerance. The verdict is not asserted: the
// imposed slip leaves a pad 0.8 mm in the tube at the moment it is applied.
TEST(Supports, AReplanDuringTheLiftLiftsTheRestOfTheWay) {
  const fs::path out = tmpDir("replan");
  std::string log;
  const int rc = solve(src("scenarios/takeout.yaml"),
                       "--seed 2 --support real,fixture --execute --disturb t=4.40,target=ring,slip=0.006", out, log);
  ASSERT_TRUE(rc == 0 || rc == 1) << log;
  const json exe = readJson(out / "execution.json");
  EXPECT_LT(exe.at("final_ring").at("position_error_m").get<double>(), 0.005);
  ASSERT_GE(exe.at("replans").size(), 1u) << "the disturbance no longer triggers a replan\n" << log;
  EXPECT_TRUE(exe["replans"][0]["success"].get<bool>()) << exe["replans"][0].dump();
  ASSERT_TRUE(fs::exists(out / "executed_plan.json"));
  const json spliced = readJson(out / "executed_plan.json");
  ASSERT_EQ(spliced.at("support_contacts").size(), 1u);
  const json& lift = spliced["support_contacts"][0];
  EXPECT_EQ(lift.at("segment"), "lift");
  // The spliced plan's lift covers the played part and the replan's rest of it. (It is not
  // re-checked by the validator: the imposed slip is a jump of the ring in the hand between the
  // played part and the replan, which the validator rightly reports as a step and a slip.)
  EXPECT_GT(lift.at("to").get<int>(), exe["replans"][0].value("sample", 0));
  EXPECT_GT(lift.at("to").get<int>(), 0);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

// FlipReinsert's goal hangs on hole_b's rim. Level 1's last edge to it (seed 1) turned the ring
// 0.64 rad in its final 15 mm beside the card, where no grasp that can let go kept its IK, and
// the search ran into the time limit. The goal is now approached by a straight translation in
// its own orientation: the plan solves, passes the validator at zero tolerance, and its ring
// keeps the goal's orientation over the approach's last millimetres before the drop.
TEST(Supports, ARestingGoalIsApproachedInItsOwnOrientation) {
  const fs::path out = tmpDir("approach");
  std::string log;
  ASSERT_EQ(solve(src("scenarios/flipreinsert.yaml"), "--seed 1 --support real", out, log), 0) << log;
  const json plan = readJson(out / "plan.json"), report = readJson(out / "report.json");
  const json& goal = report.at("supports").at("goal");
  const double approach = goal.at("approach_m").get<double>();
  EXPECT_GT(approach, 0.005);
  EXPECT_LE(approach, 0.02 + 1e-9);
  const auto r = plancheck::validate(out.string(), [](int a0, int b0, int a1, int b1) {
    return testutil::topologyOf("flipreinsert", a0, b0, a1, b1);
  }, 0.0);
  EXPECT_TRUE(r.ok) << r.summary();
  // The drop pose is the plan's last ring; back from it the ring only translates, for the approach.
  const json& samples = plan.at("samples");
  const json& last = samples.back().at("ring");
  const Eigen::Quaterniond q0(last[3].get<double>(), last[4].get<double>(), last[5].get<double>(), last[6].get<double>());
  double reach = 0;
  for (size_t k = samples.size(); k-- > 0;) {
    const json& ring = samples[k].at("ring");
    const Eigen::Quaterniond q(ring[3].get<double>(), ring[4].get<double>(), ring[5].get<double>(), ring[6].get<double>());
    if (q.angularDistance(q0) > 1e-6) break;
    reach = std::max(reach, (pos(ring) - pos(last)).norm());
  }
  EXPECT_GT(reach, approach - 1e-6) << "the ring turns within the approach";
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

// Unseen instances (docs/physics.md "Unseen instances", scripts/support_sweep.py): hooked starts
// from `tangle instances all --count 6 --seed 7` (tests/fixtures/supports). The settle runs
// before level 1, so a time limit of 1 ms stops each solve right after it (exit 1, the settle
// in report.json) unless the settle refuses the start (exit 2).

namespace {

// `tangle solve FIXTURE --time-limit 0.001`: the exit code, the log and the report's settled
// `end` ("start" or "goal").
int settleOnly(const std::string& fixture, std::string& log, json& settled, const char* end = "start") {
  const fs::path out = tmpDir("settle_" + fixture);
  const int rc = solve(src("tests/fixtures/supports/" + fixture + ".yaml"), "--seed 1 --time-limit 0.001", out, log);
  if (fs::exists(out / "report.json")) settled = readJson(out / "report.json").at("supports").value(end, json());
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
  return rc;
}

// The fixture's settled start or goal (report.json `supports.start` / `.goal`; a missing field
// fails the test).
json settledEnd(const std::string& fixture, const char* end) {
  std::string log;
  json settled;
  EXPECT_EQ(settleOnly(fixture, log, settled, end), 1) << log;
  return settled.is_object() ? settled : json::object();
}
json settledStart(const std::string& fixture) { return settledEnd(fixture, "start"); }

// The fixture's start refused: exit 2, one line naming the file and ring.start, with `why`.
void expectStartRefused(const std::string& fixture, const std::string& why) {
  std::string log;
  json st;
  EXPECT_EQ(settleOnly(fixture, log, st), 2) << log;
  EXPECT_NE(log.find(fixture + ".yaml: ring.start: "), std::string::npos) << log;
  EXPECT_NE(log.find(why), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
}

}  // namespace

// The ring, through hole_a, swings 184 mm as it comes to hang on the card: more than an unlinked
// ring may fall (kMaxSettleTravel), but a linked ring cannot leave the card. Before the rule:
// exit 2, `ring.start: nothing close under it to rest on: ...`.
TEST(Supports, AHookedStartThatSwingsFarStillRestsOnTheCard) {
  const json st = settledStart("hooked-far");
  EXPECT_GT(st.at("moved_m").get<double>(), 0.1);
  EXPECT_EQ(st.at("support"), "card");
  EXPECT_GT(st.at("lift_m").get<double>(), 0.0);
}

// Comes to rest after 5.8 s (the settle used to stop at 3 s: "does not come to rest within 3.0 s").
TEST(Supports, ASlowSwingIsWaitedFor) {
  const json st = settledStart("slow-swing");
  EXPECT_GT(st.at("rest_time_s").get<double>(), 3.0);
  EXPECT_LT(st.at("speed_m_s").get<double>(), 0.001);
}

// On the card with MuJoCo's default contact softness physics wedged this ring 4.0 mm into
// card_bottom, and the settle refuses a rest deeper than 0.75 mm (kMaxRestDepth). The stiff card
// (scripts/gen_puzzle.py CARD_CONTACT) holds it at the surface: it settles and is planned from.
// (No random instance of 160 wedges on the stiff card; the refusal is tested on a softened copy
// of the card below.)
TEST(Supports, ARingTheSoftCardWedgedRestsOnTheStiffOne) {
  const json st = settledStart("wedged");
  EXPECT_LT(st.at("depth_m").get<double>(), 0.00075);
  EXPECT_EQ(st.at("support"), "card");
}

// The refusal of a wedged rest, on the card physics wedged it into: the same start in the scene
// with the card's contact softened back to MuJoCo's defaults (the stiff card's solref and
// priority taken out of a copy of models/puzzle/puzzle.xml) rests 4.0 mm deep and is refused,
// exit 2, one line naming the file and ring.start.
TEST(Supports, AStartWedgedIntoASoftCardIsRefused) {
  const fs::path dir = tmpDir("soft_card");
  fs::create_directories(dir / "puzzle");
  fs::create_directory_symlink(src("models/pr2"), dir / "pr2");
  fs::copy_file(src("models/scene.xml"), dir / "scene.xml");
  std::string puzzle = testutil::slurp(src("models/puzzle/puzzle.xml"));
  const std::string stiff = " solref=\"0.005 1\" priority=\"1\"";
  const size_t at = puzzle.find(stiff);
  ASSERT_NE(at, std::string::npos) << "the card's contact in models/puzzle/puzzle.xml changed";
  puzzle.erase(at, stiff.size());
  std::ofstream(dir / "puzzle" / "puzzle.xml") << puzzle;
  std::string yaml = testutil::slurp(src("tests/fixtures/supports/wedged.yaml"));
  for (size_t k = yaml.find("../../../"); k != std::string::npos; k = yaml.find("../../../")) yaml.replace(k, 9, src(""));
  const std::string scene = src("models/scene.xml");
  yaml.replace(yaml.find(scene), scene.size(), (dir / "scene.xml").string());
  const fs::path scenario = dir / "wedged-soft.yaml";
  std::ofstream(scenario) << yaml;
  std::string log;
  EXPECT_EQ(solve(scenario.string(), "--seed 1 --time-limit 0.001", dir / "out", log), 2) << log;
  EXPECT_NE(log.find("wedged-soft.yaml: ring.start: "), std::string::npos) << log;
  EXPECT_NE(log.find("physics wedged it into its support"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  if (!HasFailure()) fs::remove_all(dir);
}

// Through both holes when released, out of hole_a at rest: the settled start is another
// problem's start; refused at ring.start naming both linkings.
TEST(Supports, ASettleThatChangesTheLinkingIsRefused) {
  expectStartRefused("relinked", "changes its linking with the holes");
}

// The basis of the verdict's maxRestTwist (exec/measurements.hpp): CenterHook's settled goal,
// turned 0.2 rad either way about the ring's own axis, rests where it is put (friction holds it;
// measured 0.019 / 0.013 rad of turn in the settle). Turned 0.1 rad about an axis in its plane
// instead, it does not (0.04-2.3 rad, docs/physics.md): the support sets the tilt, not the twist.
TEST(Supports, ARestingRingStaysTurnedAboutItsOwnAxis) {
  for (const char* fixture : {"twisted-plus", "twisted-minus"}) {
    const json g = settledEnd(fixture, "goal");
    EXPECT_LT(g.value("turned_rad", 1.0), 0.05) << fixture;
    EXPECT_LT(g.value("moved_m", 1.0), 0.003) << fixture;
    EXPECT_EQ(g.value("support", ""), "card") << fixture;
  }
}

// CenterHook's settled goal hangs flush against the card, where no grasp of either arm reaches
// its free pose: the solve lets go of the ring higher on its own fall, at a pose whose settle
// (at planning time) lands on the settled goal without a deep impact, and physics puts it there:
// the verdict passes, the ring tilted at most 0.05 rad and turned about its own axis (which
// physics leaves free) at most 0.2 rad from the settled goal.
TEST(Supports, AGoalNoGraspReachesIsLetGoOfHigherOnItsFall) {
  const fs::path out = tmpDir("drop");
  std::string log;
  const int rc = solve(src("scenarios/centerhook.yaml"), "--seed 1 --support real --execute", out, log);
  EXPECT_EQ(rc, 0) << log;
  const json report = readJson(out / "report.json");
  ASSERT_TRUE(report.at("success").get<bool>()) << log;
  const json& g = report.at("supports").at("goal");
  EXPECT_EQ(report.at("supports").at("route").get<std::string>().rfind("drop", 0), 0u) << report.at("supports").dump();
  EXPECT_GT(g.at("drop_height_m").get<double>(), 0.01);
  EXPECT_LE(g.at("drop_impact_depth_m").get<double>(), 0.00075);
  EXPECT_LE(g.at("drop_lands_m").get<double>(), 0.001);
  const json plan = readJson(out / "plan.json");
  EXPECT_LT((pos(plan.at("goal_ring")) - pos(g.at("drop_from"))).norm(), 1e-9);
  const auto r = plancheck::validate(out.string(), [](int a0, int b0, int a1, int b1) {
    return testutil::topologyOf("centerhook", a0, b0, a1, b1);
  }, 0.0);
  EXPECT_TRUE(r.ok) << r.summary();
  const json exe = readJson(out / "execution.json");
  const json& fin = exe.at("final_ring");
  EXPECT_TRUE(exe.at("passed").get<bool>()) << exe.at("reasons").dump();
  EXPECT_LT(fin.at("position_error_m").get<double>(), 0.005);
  EXPECT_LE(fin.at("tilt_rad").get<double>(), 0.05);
  EXPECT_LE(fin.at("twist_rad").get<double>(), 0.2);
  EXPECT_LT(fin.at("speed_m_s").get<double>(), 0.001);
  EXPECT_LE(exe.at("penetration").at("max_depth_m").get<double>(), 0.001);
  EXPECT_EQ(exe["support"]["goal"]["touching"], json::array({"card"}));
  if (!HasFailure()) {
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}
