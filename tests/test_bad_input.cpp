// Bad input never crashes or hangs `tangle`: every row runs the real binary on a broken scenario,
// roadmap, model or command line and expects exit code 2 (1 for a well-formed but unsolvable
// problem) with exactly one line on stderr, "tangle: <file>: <field>: <reason>", naming the file
// and the field, and no crash, exception type name or sanitizer report. The inputs are the files
// in tests/fixtures/bad_input/ (each scen_* / roadmap_* is its *_ok_reference with one thing
// broken); a few are generated into a per-row temporary folder.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "tests/test_util.hpp"

namespace {

using testutil::slurp;
using testutil::writeFile;

namespace fs = std::filesystem;

const fs::path kSource = TANGLE_SOURCE_DIR;
const fs::path kFixtures = kSource / "tests" / "fixtures" / "bad_input";

struct Outcome {
  bool timedOut = false;
  int exitCode = -1;  // -1 unless the process exited normally
  int signal = 0;     // the signal that ended it, 0 if none
  double seconds = 0;
  double cpuSeconds = 0;  // user + system of the child
  std::string out, err;
};

// Runs `tangle args...` in `cwd` with stdout/stderr captured to files, the environment plus
// `extraEnv` ("NAME=value"); kills it after `timeout` s.
Outcome runTangle(const std::vector<std::string>& args, const fs::path& cwd, double timeout,
                  const std::vector<std::string>& extraEnv = {}) {
  const std::string outPath = (cwd / "tangle.stdout").string(), errPath = (cwd / "tangle.stderr").string();
  std::vector<std::string> argvStore{TANGLE_BINARY};
  argvStore.insert(argvStore.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argvStore) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> envStore(extraEnv);
  for (char** e = environ; *e; ++e) envStore.emplace_back(*e);  // the first of a name wins in getenv
  std::vector<char*> envp;
  for (auto& e : envStore) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string dir = cwd.string();

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {  // child: only async-signal-safe calls until exec
    const int o = open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || chdir(dir.c_str()) != 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(126);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  Outcome r;
  if (pid < 0) {
    r.err = "fork failed";
    return r;
  }
  int status = 0;
  for (;;) {
    struct rusage usage {};
    const pid_t w = wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) {
      r.cpuSeconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = slurp(outPath);
  r.err = slurp(errPath);
  return r;
}

struct Case {
  std::string name;
  // "@F/" = tests/fixtures/bad_input/, "@S/" = the source tree, "@T/" = the row's temporary folder.
  std::vector<std::string> args;
  int code;                         // expected exit code
  std::vector<std::string> expect;  // substrings of the stderr line: the file, the field, the reason
  double timeLimit = 0;             // > 0: the row's time limit (plus start-up) the run must keep
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string expand(std::string s, const fs::path& tmp) {
  const std::pair<std::string, std::string> subs[] = {
      {"@F/", kFixtures.string() + "/"}, {"@S/", kSource.string() + "/"}, {"@T/", tmp.string() + "/"}};
  for (const auto& [from, to] : subs)
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  return s;
}

// The well-formed TakeOut scenario, pointing (by absolute paths) at `roadmap`.
std::string scenarioWithRoadmap(const fs::path& roadmap) {
  return "name: with_roadmap\nproblem: TakeOut\n"
         "scene_model: \"" + (kSource / "models/scene.xml").string() + "\"\n"
         "object_model: \"" + (kSource / "models/puzzle/ring_card.xml").string() + "\"\n"
         "roadmap: \"" + roadmap.string() + "\"\n"
         "card_pose: [0.65, 0.0, 0.95, 0.5, 0.5, 0.5, 0.5]\n"
         "ring:\n  start: \"-0.08,0.08,0:x20y90z180\"\n  goal: \"-0.08,0.02,-0.22:x-90\"\n"
         "planning:\n  resolution: 0.001\n  time_limit: 30\n";
}

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "tangle_bad_input_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    tmp_ = tmpl;
    // A writable copy of the committed roadmap for `roadmap init/add/grow`, and for every
    // fixture roadmap a scenario that uses it (so `tangle ring` meets the same broken file).
    fs::copy_file(kSource / "scenarios/roadmaps/ring_card.yaml", tmp_ / "roadmap.yaml");
    for (const auto& e : fs::directory_iterator(kFixtures)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("roadmap_", 0) == 0) writeFile(tmp_ / ("scen_with_" + n), scenarioWithRoadmap(e.path()));
    }
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
  fs::path tmp_;
};

// Far above any real run of these rows (a second or two, more on a loaded machine): only a hang
// gets there. How fast an input is rejected is not timed (wall time is the machine's load);
// what makes it fast is checked instead: a snapshot checks its inputs before any GL work.
constexpr double kHangSeconds = 120;

// Makes every GL context unusable (MuJoCo's mjr_makeContext then fails: "OpenGL version 1.5 or
// higher required"), so a snapshot row that gets its input error still checked the input first.
const std::vector<std::string> kNoGl = {"MESA_GL_VERSION_OVERRIDE=1.0"};

TEST_P(BadInput, OneLineAndTheRightExitCode) {
  const Case& c = GetParam();
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(expand(a, tmp_));
  const bool snapshot = !args.empty() && args[0] == "snapshot";
  const Outcome r = runTangle(args, tmp_, kHangSeconds, snapshot ? kNoGl : std::vector<std::string>{});
  SCOPED_TRACE("stderr: " + r.err);
  ASSERT_FALSE(r.timedOut) << "tangle hung";
  ASSERT_EQ(r.signal, 0) << "tangle died of signal " << r.signal;
  EXPECT_EQ(r.exitCode, c.code);
  if (c.timeLimit > 0) {
    // Wall time while the process did not run is the machine's load, not tangle's overrun: a run
    // starved on a loaded machine gets that time (wall - CPU) back, never more, so a run that
    // overran while running still fails.
    const double starved = std::max(0.0, r.seconds - r.cpuSeconds);
    EXPECT_LE(r.seconds, c.timeLimit + starved)
        << "the time limit was not honoured: wall " << r.seconds << " s, CPU " << r.cpuSeconds << " s";
  }

  ASSERT_FALSE(r.err.empty()) << "nothing on stderr";
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr is not exactly one line";
  EXPECT_EQ(r.err.rfind("tangle: ", 0), 0u) << "does not start with 'tangle: '";
  for (const auto& want : c.expect) EXPECT_NE(r.err.find(expand(want, tmp_)), std::string::npos) << "missing '" << want << "'";
  for (const char* never : {"terminate called", "what()", "std::", "YAML::", "CLI::", "tangle::", "internal error",
                            "Sanitizer", "runtime error:", "Segmentation", "Aborted", "core dumped",
                            "invalid_argument", "out_of_range", "bad_alloc", "BadConversion", "BadSubscript"})
    EXPECT_EQ(r.err.find(never), std::string::npos) << "stderr contains '" << never << "'";
}

std::vector<Case> ring(std::vector<Case> rows) {
  for (auto& r : rows) {
    r.args.insert(r.args.begin(), "ring");
    r.args.insert(r.args.end(), {"--out", "@T/out"});
  }
  return rows;
}

std::vector<Case> allCases() {
  std::vector<Case> v;
  auto add = [&](std::vector<Case> rows) { v.insert(v.end(), rows.begin(), rows.end()); };

  // --- Scenario YAML: `tangle ring SCEN --out DIR` ---
  add(ring({
      {"ScenarioMissingFile", {"@F/scen_no_such_file.yaml"}, 2, {"scen_no_such_file.yaml", "no such file"}},
      {"ScenarioYamlSyntax", {"@F/scen_yaml_syntax.yaml"}, 2, {"scen_yaml_syntax.yaml", "YAML error at line 10"}},
      {"ScenarioEmpty", {"@F/scen_empty.yaml"}, 2, {"scen_empty.yaml", "must be a YAML map"}},
      {"ScenarioNotAMap", {"@F/scen_not_a_map.yaml"}, 2, {"scen_not_a_map.yaml", "must be a YAML map"}},
      {"ScenarioMissingName", {"@F/scen_missing_name.yaml"}, 2, {"scen_missing_name.yaml", ": name: missing"}},
      {"ScenarioMissingProblem", {"@F/scen_missing_problem.yaml"}, 2, {"scen_missing_problem.yaml", ": problem: missing"}},
      {"ScenarioMissingRingStart", {"@F/scen_missing_ring_start.yaml"}, 2, {"scen_missing_ring_start.yaml", ": ring.start: missing"}},
      {"ScenarioRingNotAMap", {"@F/scen_ring_scalar.yaml"}, 2, {"scen_ring_scalar.yaml", ": ring: must be a map"}},
      {"ScenarioPlanningNotAMap", {"@F/scen_planning_scalar.yaml"}, 2, {"scen_planning_scalar.yaml", ": planning: must be a map"}},
      {"ScenarioTimeLimitNotANumber", {"@F/scen_time_limit_abc.yaml"}, 2, {"scen_time_limit_abc.yaml", ": planning.time_limit: must be a finite number"}},
      {"ScenarioUnknownField", {"@F/scen_unknown_field.yaml"}, 2, {"scen_unknown_field.yaml", ": colour: unknown field"}},
      {"ScenarioUnknownProblem", {"@F/scen_unknown_problem.yaml"}, 2, {"scen_unknown_problem.yaml", ": problem: unknown problem 'TakeOff'"}},
      {"ScenarioUnknownSupport", {"@F/scen_support_unknown.yaml"}, 2, {"scen_support_unknown.yaml", ": ring.goal_support: unknown support"}},
      {"ScenarioUnknownGraspSet", {"@F/scen_grasps_unknown.yaml"}, 2, {"scen_grasps_unknown.yaml", ": planning.grasps: unknown grasp set 'both' (paper, faces)"}},
      {"ObstacleUnknownType", {"@F/scen_obstacle_type.yaml"}, 2, {"scen_obstacle_type.yaml", ": obstacles[0].type: unknown obstacle type 'sphere'"}},
      {"ObstacleSizeCount", {"@F/scen_obstacle_size_count.yaml"}, 2, {"scen_obstacle_size_count.yaml", ": obstacles[0].size: box needs 3 sizes"}},
      {"ObstacleSizeNotPositive", {"@F/scen_obstacle_size_nonpositive.yaml"}, 2, {"scen_obstacle_size_nonpositive.yaml", ": obstacles[0].size: sizes must be positive"}},
      {"ObstacleDuplicateName", {"@F/scen_obstacle_duplicate.yaml"}, 2, {"scen_obstacle_duplicate.yaml", ": obstacles[1].name: duplicate obstacle name 'lid'"}},
      {"ObstacleNameBreaksXml", {"@F/scen_obstacle_bad_name.yaml"}, 2, {"scen_obstacle_bad_name.yaml", ": obstacles[0].name: "}},
      {"ObstacleUnknownFrame", {"@F/scen_obstacle_frame.yaml"}, 2, {"scen_obstacle_frame.yaml", ": obstacles[0].frame: must be world or card"}},
      {"ObstacleNotAMap", {"@F/scen_obstacle_not_map.yaml"}, 2, {"scen_obstacle_not_map.yaml", ": obstacles[0]: must be a map"}},
      {"PoseNonUnitQuaternion", {"@F/scen_nonunit_quat.yaml"}, 2, {"scen_nonunit_quat.yaml", ": card_pose: quaternion is not unit"}},
      {"PoseNaN", {"@F/scen_nan_pose.yaml"}, 2, {"scen_nan_pose.yaml", ": ring.goal[0]: must be a finite number"}},
      {"PoseBadRotationToken", {"@F/scen_bad_rotation.yaml"}, 2, {"scen_bad_rotation.yaml", ": ring.start: rotation axis 'w'"}},
      {"StartInCollision", {"@F/scen_start_collision.yaml"}, 2, {"scen_start_collision.yaml", ": ring.start: in collision"}},
      {"WrongTopology", {"@F/scen_wrong_topology.yaml"}, 2, {"scen_wrong_topology.yaml", ": ring: TakeOut: start must be hooked"}},
      {"MissingRoadmapFile", {"@F/scen_missing_roadmap.yaml"}, 2, {"scen_missing_roadmap.yaml", ": roadmap: file", "no_such_roadmap.yaml", "does not exist"}},
      {"MissingObjectModel", {"@F/scen_missing_object_model.yaml"}, 2, {"scen_missing_object_model.yaml", ": object_model: file", "does not exist"}},
      {"MissingSceneModel", {"@F/scen_missing_scene_model.yaml"}, 2, {"scen_missing_scene_model.yaml", ": scene_model: file", "does not exist"}},
      {"ObjectModelWithoutPuzzle", {"@F/scen_no_puzzle_model.yaml"}, 2, {"no_puzzle.xml", "body 'card'", "not found"}},
      {"ObjectModelMalformed", {"@F/scen_broken_object_model.yaml"}, 2, {"model_malformed.xml", "XML parse error"}},
      {"TimeLimitNegative", {"@F/scen_time_limit_negative.yaml"}, 2, {"scen_time_limit_negative.yaml", ": planning.time_limit: must be positive"}},
      {"TimeLimitZero", {"@F/scen_time_limit_zero.yaml"}, 2, {"scen_time_limit_zero.yaml", ": planning.time_limit: must be positive"}},
      {"ResolutionZero", {"@F/scen_resolution_zero.yaml"}, 2, {"scen_resolution_zero.yaml", ": planning.resolution: must be in (0, 0.01]"}},
      {"ResolutionTooCoarse", {"@F/scen_resolution_big.yaml"}, 2, {"scen_resolution_big.yaml", ": planning.resolution: must be in (0, 0.01]"}},
  }));

  // --- Roadmap files: `tangle roadmap info FILE`, and `tangle ring` on a scenario using FILE ---
  const std::vector<std::pair<std::string, std::vector<std::string>>> roadmaps = {
      {"truncated_mid_line", {"YAML error at line 12"}},
      {"truncated_line_boundary", {": vertex_count: says 3 but the file has 2", "truncated"}},
      {"vertex_count_wrong", {": vertex_count: says 4 but the file has 3"}},
      {"edge_count_wrong", {": edge_count: says 3 but the file has 2"}},
      {"edge_missing_vertex", {": edges[1]: names vertex 7, which does not exist"}},
      {"edge_triple", {": edges[1]: must be a pair of vertex indices"}},
      {"duplicate_vertex", {": vertices[2]: duplicate of vertices[0]"}},
      {"duplicate_edge", {": edges[1]: duplicate edge"}},
      {"loop_edge", {": edges[1]: is a loop"}},
      {"wrong_version", {": version: unsupported version 2"}},
      {"version_not_number", {": version: must be an integer"}},
      {"wrong_format", {": format: expected 'tangle-ring-roadmap'"}},
      {"vertex_6_numbers", {": vertices[1]: a pose needs 7 numbers", "got 6"}},
      {"vertex_nonunit", {": vertices[1]: quaternion is not unit"}},
      {"vertex_nan", {": vertices[1]: pose has a NaN"}},
      {"missing_end", {": end: missing"}},
      {"end_false", {": end: must be true"}},
      {"notes_not_strings", {": notes[0]: must be a string"}},
      {"geometry_not_string", {": geometry: must be a string"}},
      {"not_a_map", {": format: missing"}},
  };
  for (const auto& [stem, reason] : roadmaps) {
    const std::string file = "roadmap_" + stem + ".yaml";
    std::vector<std::string> expect{file};
    expect.insert(expect.end(), reason.begin(), reason.end());
    std::string camel;  // truncated_mid_line -> TruncatedMidLine
    bool up = true;
    for (char ch : stem) {
      if (ch == '_') {
        up = true;
        continue;
      }
      camel += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
      up = false;
    }
    v.push_back({"RoadmapInfo" + camel, {"roadmap", "info", "@F/" + file}, 2, expect});
    v.push_back({"RingWithRoadmap" + camel, {"ring", "@T/scen_with_" + file, "--out", "@T/out"}, 2, expect});
  }

  // --- Models: `tangle check`, `tangle snapshot`, `tangle urdf2mjcf` ---
  for (const std::string& cmd : {std::string("check"), std::string("snapshot")}) {
    auto args = [&](const std::string& model) {
      std::vector<std::string> a{cmd, model};
      if (cmd == "snapshot") a.push_back("@T/out.png");
      return a;
    };
    const std::string pre = cmd == "check" ? "Check" : "Snapshot";
    add({
        {pre + "MissingFile", args("@F/no_such_model.xml"), 2, {"no_such_model.xml", "no such file"}},
        {pre + "Directory", args("@F/"), 2, {"bad_input", "not a regular file"}},
        {pre + "MalformedXml", args("@F/model_malformed.xml"), 2, {"model_malformed.xml", "XML parse error", "Line number=3"}},
        {pre + "MujocoRejects", args("@F/model_unknown_attribute.xml"), 2,
         {"model_unknown_attribute.xml", "unrecognized attribute: 'bogus'", "Element 'geom', line 3"}},
        {pre + "MalformedUrdf", args("@F/urdf_malformed.urdf"), 2, {"urdf_malformed.urdf", "malformed URDF"}},
        // A URDF goes through urdfdom first (as in urdf2mjcf), not only MuJoCo's own import.
        {pre + "UrdfRevoluteWithoutLimit", args("@F/urdf_revolute_no_limit.urdf"), 2,
         {"urdf_revolute_no_limit.urdf", "shoulder", "does not specify limits"}},
        {pre + "UrdfLowerAboveUpper", args("@F/urdf_limit_inverted.urdf"), 2,
         {"urdf_limit_inverted.urdf", ": joint 'shoulder': lower limit above upper limit"}},
        {pre + "UrdfByRootElement", args("@F/urdf_limit_inverted_xml_ext.xml"), 2,
         {"urdf_limit_inverted_xml_ext.xml", ": joint 'slider': lower limit above upper limit"}},
        {pre + "UrdfMissing", args("@F/no_such_model.urdf"), 2, {"no_such_model.urdf", "no such file"}},
    });
  }
  add({
      {"CheckModelWithoutPuzzle", {"check", "@S/tests/fixtures/no_puzzle.xml"}, 2, {"no_puzzle.xml", "body 'card'"}},
      {"CheckNconmaxTooSmall", {"check", "@F/model_nconmax_small.xml"}, 2,
       {"model_nconmax_small.xml: size/nconmax: contact buffer full at qpos0 (room for 4 contacts)", "raise <size nconmax>"}},
      {"SnapshotUnknownKey", {"snapshot", "@S/models/scene.xml", "@T/out.png", "--key", "nope"}, 2, {"scene.xml", "key 'nope'"}},
      {"SnapshotUnknownCamera", {"snapshot", "@S/models/scene.xml", "@T/out.png", "--camera", "nope"}, 2, {"scene.xml", "camera 'nope'"}},
      {"SnapshotRingWrongCount", {"snapshot", "@S/models/scene.xml", "@T/out.png", "--ring", "1,2"}, 2, {"scene.xml", "--ring", "got 2"}},
      {"SnapshotQposWrongCount", {"snapshot", "@S/models/scene.xml", "@T/out.png", "--qpos", "1,2"}, 2, {"scene.xml", "--qpos", "got 2"}},
      {"SnapshotBadSize", {"snapshot", "@S/models/scene.xml", "@T/out.png", "--size", "0x0"}, 2, {"command line", "--size"}},
      {"SnapshotUnwritableOutput", {"snapshot", "@S/models/scene.xml", "@T/no_such_dir/out.png"}, 2, {"no_such_dir/out.png", "cannot write"}},
      {"Urdf2MjcfMissing", {"urdf2mjcf", "@F/no_such.urdf", "@T/out.xml"}, 2, {"no_such.urdf", "no such file"}},
      {"Urdf2MjcfMalformed", {"urdf2mjcf", "@F/urdf_malformed.urdf", "@T/out.xml"}, 2, {"urdf_malformed.urdf", "malformed URDF"}},
      {"Urdf2MjcfNoRobot", {"urdf2mjcf", "@F/urdf_no_robot.urdf", "@T/out.xml"}, 2, {"urdf_no_robot.urdf", "robot"}},
      {"Urdf2MjcfNoOutputDir", {"urdf2mjcf", "@S/models/pr2/pr2.urdf", "@T/no_such_dir/out.xml"}, 2, {"no_such_dir/out.xml", "does not exist"}},
  });

  // --- Command line ---
  add({
      {"CliNoSubcommand", {}, 2, {"command line", "subcommand"}},
      {"CliUnknownSubcommand", {"bogus"}, 2, {"command line", "unknown subcommand 'bogus'"}},
      {"CliUnknownNestedSubcommand", {"roadmap", "bogus", "@T/roadmap.yaml"}, 2, {"command line", "unknown subcommand 'bogus'"}},
      {"CliUnknownFlag", {"check", "--bogus", "@S/models/scene.xml"}, 2, {"command line", "--bogus"}},
      {"CliMissingArgument", {"check"}, 2, {"command line", "model is required"}},
      {"CliMissingOut", {"ring", "@F/scen_ok_reference.yaml"}, 2, {"command line", "--out"}},
      {"CliSeedNotANumber", {"ring", "@F/scen_ok_reference.yaml", "--out", "@T/out", "--seed", "abc"}, 2, {"command line", "--seed", "abc"}},
      {"CliTimeLimitNegative", {"ring", "@F/scen_ok_reference.yaml", "--out", "@T/out", "--time-limit", "-1"}, 2, {"command line", "--time-limit"}},
      {"CliTimeLimitZero", {"ring", "@F/scen_ok_reference.yaml", "--out", "@T/out", "--time-limit", "0"}, 2, {"command line", "--time-limit"}},
      {"SolveUnknownGraspSet", {"solve", "@F/scen_ok_reference.yaml", "--grasps", "other", "--out", "@T/out"}, 2,
       {"command line", "--grasps", "unknown grasp set 'other'"}},
      {"SolveUnknownCamera", {"solve", "@F/scen_unknown_camera.yaml", "--out", "@T/out"}, 2,
       {"scen_unknown_camera.yaml", "camera", "no camera named 'no_such_camera'"}},
      {"CliGrowTimeNegative", {"roadmap", "grow", "@T/roadmap.yaml", "--start", "0,0.3,0", "--goal", "0,0.35,0", "--time", "-1"}, 2,
       {"command line", "--time", "positive"}},
      {"RoadmapInitExisting", {"roadmap", "init", "@T/roadmap.yaml"}, 2, {"roadmap.yaml", "already exists"}},
      {"RoadmapInfoMissing", {"roadmap", "info", "@T/no_such_roadmap.yaml"}, 2, {"no_such_roadmap.yaml", "no such file"}},
      {"RoadmapAddBadPose", {"roadmap", "add", "@T/roadmap.yaml", "1,2"}, 2, {"command line", "POSE", "'1,2'"}},
      {"RoadmapAddBadRotation", {"roadmap", "add", "@T/roadmap.yaml", "0,0.3,0:q9"}, 2, {"command line", "POSE", "rotation axis 'q'"}},
      {"RoadmapAddInCollision", {"roadmap", "add", "@T/roadmap.yaml", "0,0,0"}, 2, {"command line", "POSE", "in collision"}},
      {"RoadmapAddMissingModel", {"roadmap", "add", "@T/roadmap.yaml", "0,0.3,0", "--model", "@F/no_such_model.xml"}, 2,
       {"no_such_model.xml", "no such file"}},
      {"RoadmapGrowStartInCollision", {"roadmap", "grow", "@T/roadmap.yaml", "--start", "0,0,0", "--goal", "0,0.3,0"}, 2,
       {"command line", "--start", "in collision"}},
      {"RoadmapVerifyMalformedModel", {"roadmap", "info", "@T/roadmap.yaml", "--verify", "--model", "@F/model_malformed.xml"}, 2,
       {"model_malformed.xml", "XML parse error"}},
  });

  // --- Well-formed but unsolvable: the ring is caged on the card; time_limit 2 s ---
  v.push_back({"UnsolvableCagedTakeOut", {"ring", "@F/scen_takeout_caged.yaml", "--out", "@T/out"}, 1,
               {"scen_takeout_caged.yaml", "no ring path"}, 2 * 1.1 + 1});
  return v;
}

// kNoGl really breaks rendering: without this the snapshot rows could not fail for GL work done
// before the inputs are checked.
TEST(BadInputSnapshot, NoGlEnvironmentMakesRenderingFail) {
  std::string tmpl = (fs::temp_directory_path() / "tangle_bad_input_XXXXXX").string();
  ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
  const fs::path tmp = tmpl;
  const Outcome r = runTangle({"snapshot", (kSource / "tests/fixtures/render_colors.xml").string(),
                               (tmp / "out.png").string(), "--size", "64x48"}, tmp, kHangSeconds, kNoGl);
  EXPECT_NE(r.exitCode, 0) << "rendered although GL was made unusable";
  EXPECT_NE(r.err.find("OpenGL"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out.png"));
  std::error_code ec;
  fs::remove_all(tmp, ec);
}

INSTANTIATE_TEST_SUITE_P(Tangle, BadInput, ::testing::ValuesIn(allCases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

// The references the broken fixtures are made from are themselves good: each row fails for the
// one thing broken in it, not for something the reference already got wrong.
TEST(BadInputFixtures, ReferencesAreAccepted) {
  std::string tmpl = (fs::temp_directory_path() / "tangle_bad_input_XXXXXX").string();
  ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
  const fs::path tmp = tmpl;
  const Outcome info = runTangle({"roadmap", "info", (kFixtures / "roadmap_ok_reference.yaml").string()}, tmp, 15);
  EXPECT_EQ(info.exitCode, 0) << info.err;
  writeFile(tmp / "scen.yaml", scenarioWithRoadmap(kFixtures / "roadmap_ok_reference.yaml"));
  // A 3-vertex roadmap far from the card cannot solve TakeOut, but the scenario must load and
  // pass every check: exit 0 or 1, never 2.
  const Outcome ring = runTangle({"ring", (tmp / "scen.yaml").string(), "--out", (tmp / "out").string(),
                                  "--time-limit", "1"}, tmp, 15);
  EXPECT_TRUE(ring.exitCode == 0 || ring.exitCode == 1) << ring.err;
  // The urdf_* rows break this URDF; urdfdom and MuJoCo's own import both accept it.
  const Outcome urdf = runTangle({"check", (kFixtures / "urdf_ok_reference.urdf").string()}, tmp, 15);
  EXPECT_EQ(urdf.exitCode, 0) << urdf.err;
  const Outcome urdfShot = runTangle({"snapshot", (kFixtures / "urdf_ok_reference.urdf").string(),
                                      (tmp / "urdf.png").string(), "--size", "64x48"}, tmp, 15);
  EXPECT_EQ(urdfShot.exitCode, 0) << urdfShot.err;
  const Outcome scen = runTangle({"ring", (kFixtures / "scen_ok_reference.yaml").string(), "--out",
                                  (tmp / "out").string(), "--time-limit", "5"}, tmp, 20);
  EXPECT_EQ(scen.exitCode, 0) << scen.err;
  std::error_code ec;
  fs::remove_all(tmp, ec);
}

}  // namespace
