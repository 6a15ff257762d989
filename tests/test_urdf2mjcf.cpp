// The URDF -> MJCF converter: the committed models/pr2/pr2.xml is exactly what the converter makes
// from models/pr2/pr2.urdf (library and CLI), the output is includable, the conversion rules hold
// on small URDFs, and bad input fails with one line and exit code 2.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "modelgen/urdf2mjcf.hpp"
#include "modelgen/urdf_chain.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"
#include "tests/test_util.hpp"

namespace {

using testutil::slurp;
using testutil::writeFile;

namespace fs = std::filesystem;
using tangle::modelgen::convertUrdfFile;
using tangle::modelgen::urdfToMjcf;

const std::string kUrdf = tangle::sim::sourcePath("models/pr2/pr2.urdf");
const std::string kMjcf = tangle::sim::sourcePath("models/pr2/pr2.xml");
const char* kRegenerate =
    "models/pr2/pr2.xml is stale. Regenerate it from the source tree with:\n"
    "  build/bin/tangle urdf2mjcf models/pr2/pr2.urdf models/pr2/pr2.xml";

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "tangle_urdf2mjcf_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct RunResult {
  int code;
  std::string out, err;
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

RunResult runTangle(const TempDir& dir, const std::string& args) {
  const fs::path out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string cmd = quote(TANGLE_BINARY) + " " + args + " >" + quote(out.string()) + " 2>" +
                          quote(err.string());
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Loads MJCF text from a file in `dir`; returns nullptr and the error on failure.
tangle::sim::ModelPtr loadText(const TempDir& dir, const std::string& name, const std::string& xml) {
  writeFile(dir.path() / name, xml);
  return tangle::sim::loadModel((dir.path() / name).string());
}

TEST(urdf2mjcf, LibraryOutputMatchesCommittedModel) {
  const std::string generated = convertUrdfFile(kUrdf);
  ASSERT_TRUE(fs::exists(kMjcf)) << kRegenerate;
  EXPECT_TRUE(generated == slurp(kMjcf)) << kRegenerate;
}

TEST(urdf2mjcf, OutputIsDeterministic) {
  EXPECT_EQ(convertUrdfFile(kUrdf), convertUrdfFile(kUrdf));
}

TEST(urdf2mjcf, CliOutputMatchesCommittedModel) {
  TempDir dir;
  const fs::path out = dir.path() / "pr2.xml";
  const RunResult r = runTangle(dir, "urdf2mjcf " + quote(kUrdf) + " " + quote(out.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(slurp(out) == slurp(kMjcf)) << kRegenerate;
  // No temp file is left beside the output.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) files += e.path().extension() == ".xml";
  EXPECT_EQ(files, 1);
}

TEST(urdf2mjcf, CliMissingFileExitsTwoWithOneLine) {
  TempDir dir;
  const std::string missing = (dir.path() / "no_such_robot.urdf").string();
  const RunResult r = runTangle(dir, "urdf2mjcf " + quote(missing) + " " + quote((dir.path() / "o.xml").string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "o.xml"));
}

TEST(urdf2mjcf, CliMalformedUrdfExitsTwoWithOneLine) {
  TempDir dir;
  const std::vector<std::string> bad = {
      "<robot name=\"x\"><link name=\"a\"></robot",                                  // broken XML
      "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\">"     // dangling child
      "<parent link=\"a\"/><child link=\"b\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
      "</joint></robot>",
      "not xml at all",
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const fs::path in = dir.path() / ("bad" + std::to_string(i) + ".urdf");
    writeFile(in, bad[i]);
    const RunResult r = runTangle(dir, "urdf2mjcf " + quote(in.string()) + " " + quote((dir.path() / "o.xml").string()));
    EXPECT_EQ(r.code, 2) << bad[i];
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(in.string()), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

const char* kMeshUrdf = R"(<robot name="m">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="arm.stl"/></geometry></collision>
  </link>
</robot>)";

TEST(urdf2mjcf, MeshGeometryIsRejectedNamingTheLink) {
  try {
    urdfToMjcf(kMeshUrdf, "mesh.urdf");
    FAIL() << "expected InputError";
  } catch (const tangle::InputError& e) {
    EXPECT_EQ(e.where(), "mesh.urdf");
    EXPECT_EQ(e.field(), "link 'arm'");
  }
  TempDir dir;
  writeFile(dir.path() / "mesh.urdf", kMeshUrdf);
  const RunResult r = runTangle(dir, "urdf2mjcf " + quote((dir.path() / "mesh.urdf").string()) + " " +
                                   quote((dir.path() / "o.xml").string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("'arm'"), std::string::npos) << r.err;
}

TEST(urdf2mjcf, LibraryErrorsAreInputErrors) {
  EXPECT_THROW(convertUrdfFile("/nonexistent/dir/robot.urdf"), tangle::InputError);
  EXPECT_THROW(urdfToMjcf("<robot name='x'><link name='a'/>", "t.urdf"), tangle::InputError);
  EXPECT_THROW(urdfToMjcf("<robot name='x'><link name='a'/><link name='b'/></robot>", "t.urdf"),
               tangle::InputError);  // two roots
}

// A small robot exercising every rule: file order of children, fixed child body, frame link ->
// site, continuous joint, mimic with multiplier/offset, parent-child and overlap excludes.
const char* kSmallUrdf = R"(<robot name="small">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="root">
    <inertial><mass value="2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <joint name="z_first" type="continuous"><parent link="root"/><child link="wheel"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><dynamics damping="0.5"/></joint>
  <link name="wheel">
    <inertial><origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/><mass value="1"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry><material name="red"/></visual>
    <collision><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="a_second" type="revolute"><parent link="root"/><child link="finger"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="1"/>
    <mimic joint="z_first" multiplier="2" offset="0.1"/></joint>
  <link name="finger">
    <inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="fixed_cover" type="fixed"><parent link="wheel"/><child link="cover"/><origin xyz="0 0 -0.12"/></joint>
  <link name="cover">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed"><parent link="cover"/><child link="tool"/><origin xyz="0 0 0.05" rpy="0 0 0"/></joint>
  <link name="tool"/>
</robot>)";

TEST(urdf2mjcf, ConversionRulesOnASmallRobot) {
  const std::string xml = urdfToMjcf(kSmallUrdf, "small.urdf");
  // Children in file order (z_first before a_second although std::map would sort them).
  EXPECT_LT(xml.find("name=\"wheel\""), xml.find("name=\"finger\""));
  EXPECT_NE(xml.find("<joint name=\"z_first\" type=\"hinge\" axis=\"0 0 1\" damping=\"0.5\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("polycoef=\"0.1 2 0 0 0\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<site name=\"tool\" pos=\"0 0 0.05\""), std::string::npos) << xml;
  EXPECT_EQ(xml.find("name=\"tool\" pos=\"0 0 0.05\">"), std::string::npos) << "tool must not be a body";
  EXPECT_NE(xml.find("<exclude body1=\"root\" body2=\"wheel\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<exclude body1=\"wheel\" body2=\"cover\"/>"), std::string::npos);
  // cover overlaps root through wheel's single joint: excluded by the overlap rule.
  EXPECT_NE(xml.find("<exclude body1=\"root\" body2=\"cover\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<material name=\"red\" rgba=\"1 0 0 1\"/>"), std::string::npos);
  EXPECT_EQ(xml.find("<option"), std::string::npos);
  EXPECT_EQ(xml.find("<keyframe"), std::string::npos);

  TempDir dir;
  const auto m = loadText(dir, "small.xml", xml);
  const int wheel = mj_name2id(m.get(), mjOBJ_BODY, "wheel");
  const int cover = mj_name2id(m.get(), mjOBJ_BODY, "cover");
  ASSERT_GE(wheel, 0);
  ASSERT_GE(cover, 0);
  EXPECT_EQ(m->body_parentid[cover], wheel);
  EXPECT_FALSE(m->jnt_limited[mj_name2id(m.get(), mjOBJ_JOINT, "z_first")]);
  // Inertia given with a rotated frame is rotated into the link frame: 0.2 about x, 0.1 about y.
  EXPECT_NEAR(m->body_mass[wheel], 1.0, 1e-12);
  const double sum = m->body_inertia[3 * wheel] + m->body_inertia[3 * wheel + 1] + m->body_inertia[3 * wheel + 2];
  EXPECT_NEAR(sum, 0.6, 1e-9);
}

TEST(urdf2mjcf, Pr2IsIncludableIntoAScene) {
  TempDir dir;
  fs::copy_file(kMjcf, dir.path() / "pr2.xml");
  const std::string scene = R"(<mujoco model="scene">
  <include file="pr2.xml"/>
  <option timestep="0.002"/>
  <default>
    <geom rgba="0.8 0.8 0.8 1"/>
    <default class="scene_obstacle"><geom contype="1" conaffinity="1"/></default>
  </default>
  <worldbody>
    <light pos="0 0 3"/>
    <geom name="floor" type="plane" size="3 3 0.1"/>
    <body name="box" pos="1.5 0 0.2"><freejoint/><geom class="scene_obstacle" type="box" size="0.05 0.05 0.05"/></body>
  </worldbody>
  <equality><joint joint1="torso_lift_joint" polycoef="0.1 0 0 0 0"/></equality>
</mujoco>)";
  const auto m = loadText(dir, "scene.xml", scene);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nu, 16);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "box"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, "r_gripper_tool_frame"), 0);
  // The robot standing on the floor makes no contact at the zero pose.
  auto d = tangle::sim::makeData(m.get());
  mj_forward(m.get(), d.get());
  for (int i = 0; i < d->ncon; ++i)
    EXPECT_GE(d->contact[i].dist, 0) << mj_id2name(m.get(), mjOBJ_GEOM, d->contact[i].geom1) << " / "
                                     << mj_id2name(m.get(), mjOBJ_GEOM, d->contact[i].geom2);
}

}  // namespace
