// Video output (render/video): ffmpeg pipe, frame PNGs, and `tangle render` on a short run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "render/png_writer.hpp"
#include "render/video.hpp"
#include "sim/error.hpp"
#include "plan/plan.hpp"
#include "sim/world.hpp"

namespace fs = std::filesystem;
using tangle::InputError;
using tangle::render::Image;
using tangle::render::VideoWriter;

namespace {

const std::string kScene = std::string(TANGLE_SOURCE_DIR) + "/models/scene.xml";

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tangle_test_video_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string capture(const std::string& cmd, int* exitCode = nullptr) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = ::pclose(p);
  if (exitCode) *exitCode = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

struct Probe {
  int width = 0, height = 0, frames = 0;
};

// ffprobe decodes the whole stream (-count_frames).
Probe probe(const fs::path& video) {
  const std::string out = capture("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                  "stream=width,height,nb_read_frames -of csv=p=0 '" +
                                  video.string() + "'");
  Probe p;
  std::sscanf(out.c_str(), "%d,%d,%d", &p.width, &p.height, &p.frames);
  return p;
}

Image gradient(int w, int h, int k) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      unsigned char* p = &img.rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = static_cast<unsigned char>((x * 255) / w);
      p[1] = static_cast<unsigned char>((y * 255) / h);
      p[2] = static_cast<unsigned char>((k * 20) % 256);
    }
  return img;
}

// Ring red (0.85 0.12 0.10) and card yellow (0.93 0.80 0.20), lit: generous hue tests.
bool isRed(const unsigned char* p) { return p[0] > 90 && p[0] > 2.2 * p[1] && p[0] > 2.2 * p[2]; }
bool isYellow(const unsigned char* p) {
  return p[0] > 110 && p[1] > 90 && p[1] > 0.6 * p[0] && p[2] < 0.5 * p[1];
}

int countPixels(const Image& img, bool (*pred)(const unsigned char*)) {
  int n = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3) n += pred(&img.rgb[i]);
  return n;
}

double variance(const Image& img) {
  double s = 0, s2 = 0;
  for (unsigned char c : img.rgb) {
    s += c;
    s2 += static_cast<double>(c) * c;
  }
  const double n = static_cast<double>(img.rgb.size());
  return s2 / n - (s / n) * (s / n);
}

// A short honest run: both arms at `home` except the right shoulder pan turning 0.3 rad inward
// over 1.5 s, the ring on its fixture; no grasp. Samples at the contract's step limits.
tangle::plan::Plan shortPlan() {
  using namespace tangle::sim;
  using namespace tangle::plan;
  ModelPtr model = loadModel(kScene);
  const mjModel* m = model.get();
  DataPtr data = makeData(m);
  mj_resetDataKeyframe(m, data.get(), mj_name2id(m, mjOBJ_KEY, "home"));
  mj_forward(m, data.get());
  Plan p;
  p.problem = "ShortRender";
  p.joints = planJointNames();
  std::vector<double> q;
  for (const auto& n : p.joints) q.push_back(data->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, n.c_str())]]);
  const int ring = mj_name2id(m, mjOBJ_BODY, "ring");
  p.startRing = p.goalRing = Pose::fromMujoco(data->xpos + 3 * ring, data->xquat + 4 * ring);
  const int n = 20;
  for (int i = 0; i <= n; ++i) {
    std::vector<double> qi = q;
    qi[0] += 0.3 * i / n;
    p.samples.push_back({1.5 * i / n, qi, p.startRing, Holder::None, Phase::Approach});
  }
  return p;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(videoWriter, EncodesTheFramesItIsGiven) {
  const fs::path dir = tempDir("writer");
  const fs::path out = dir / "v.mp4";
  {
    VideoWriter w(out.string(), 64, 48, 10);
    for (int k = 0; k < 12; ++k) w.write(gradient(64, 48, k));
    w.close();
    EXPECT_EQ(w.framesWritten(), 12);
  }
  const Probe p = probe(out);
  EXPECT_EQ(p.width, 64);
  EXPECT_EQ(p.height, 48);
  EXPECT_EQ(p.frames, 12);
  EXPECT_FALSE(fs::exists(out.string() + ".log"));  // removed on success
}

TEST(videoWriter, OddSizesArePaddedForYuv420) {
  const fs::path out = tempDir("odd") / "odd.mp4";
  VideoWriter w(out.string(), 65, 49, 5);
  for (int k = 0; k < 3; ++k) w.write(gradient(65, 49, k));
  w.close();
  const Probe p = probe(out);
  EXPECT_EQ(p.width, 66);
  EXPECT_EQ(p.height, 50);
  EXPECT_EQ(p.frames, 3);
}

TEST(videoWriter, WrongFrameSizeAndFfmpegFailureAreErrors) {
  const fs::path dir = tempDir("errors");
  {
    VideoWriter w((dir / "a.mp4").string(), 32, 32, 5);
    EXPECT_THROW(w.write(gradient(16, 16, 0)), std::invalid_argument);
    w.write(gradient(32, 32, 0));
    w.close();
  }
  // A folder that does not exist: ffmpeg cannot open its output and exits non-zero.
  VideoWriter bad((dir / "missing" / "b.mp4").string(), 32, 32, 5);
  try {
    for (int k = 0; k < 200; ++k) bad.write(gradient(32, 32, k));
    bad.close();
    ADD_FAILURE() << "ffmpeg failure not reported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
}

TEST(videoWriter, MissingFfmpegIsAClearInputError) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent-tangle-path", 1);
  try {
    VideoWriter w((tempDir("noffmpeg") / "x.mp4").string(), 32, 32, 5);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "ffmpeg");
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
}

TEST(overlay, LinesNameProblemTimePhaseAndGrasps) {
  tangle::exec::FrameInfo f;
  f.problem = "TakeOut";
  f.time = 3.256;
  f.phase = "handoff";
  f.holder = tangle::plan::Holder::Both;
  f.graspCount = 2;
  const auto lines = tangle::render::overlayLines(f);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "TakeOut");
  EXPECT_EQ(lines[1], "t = 3.26 s");
  EXPECT_EQ(lines[2], "phase: hand-off (held: both)");
  EXPECT_EQ(lines[3], "grasps: 2");
  // A hand-off's steps while the other gripper holds; the first approach (ring on its fixture)
  // and the final release (nobody holds any more) are not hand-offs.
  f.phase = "approach";
  f.holder = tangle::plan::Holder::Right;
  EXPECT_EQ(tangle::render::overlayLines(f)[2], "phase: hand-off: approach (held: right)");
  f.phase = "release";
  f.holder = tangle::plan::Holder::Left;
  EXPECT_EQ(tangle::render::overlayLines(f)[2], "phase: hand-off: release (held: left)");
  f.holder = tangle::plan::Holder::None;
  EXPECT_EQ(tangle::render::overlayLines(f)[2], "phase: release");
  f.phase = "approach";
  EXPECT_EQ(tangle::render::overlayLines(f)[2], "phase: approach");
  f.phase = "retreat";
  f.holder = tangle::plan::Holder::Right;
  EXPECT_EQ(tangle::render::overlayLines(f)[2], "phase: retreat (held: right)");
}

TEST(renderCommand, ShortRunGivesFramesAndAVideo) {
  const fs::path dir = tempDir("run");
  {
    tangle::sim::ModelPtr m = tangle::sim::loadModel(kScene);
    char err[512] = "";
    ASSERT_TRUE(mj_saveLastXML((dir / "scene.xml").c_str(), m.get(), err, sizeof err)) << err;
  }
  const tangle::plan::Plan plan = shortPlan();
  tangle::plan::writePlan((dir / "plan.json").string(), plan);
  // A stale frame from an earlier, longer render must not survive.
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "frames" / "frame_00999.png") << "old";

  int rc = -1;
  const std::string out = capture(quote(TANGLE_BINARY) + " render " + quote(dir.string()) +
                                      " --size 160x120 --fps 10 2>&1",
                                  &rc);
  ASSERT_EQ(rc, 0) << out;
  // 1.5 s of plan + 0.5 s settle at 10 fps: t = 0, 0.1, ..., 2.0.
  const int expected = 21;
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, expected);
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_00999.png"));
  for (int k : {0, 10, expected - 1}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    const Image img = tangle::render::readPng((dir / "frames" / name).string());
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 120);
    EXPECT_GT(variance(img), 100.0) << name;
    const int total = img.width * img.height;
    EXPECT_GT(countPixels(img, isRed), total / 200) << name << ": ring red";
    EXPECT_GT(countPixels(img, isYellow), total / 100) << name << ": card yellow";
  }
  const Probe p = probe(dir / "video.mp4");
  EXPECT_EQ(p.width, 160);
  EXPECT_EQ(p.height, 120);
  EXPECT_EQ(p.frames, expected);
  std::ifstream f(dir / "execution.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["frames"].get<int>(), expected);
  EXPECT_TRUE(j["passed"].get<bool>()) << j["reasons"].dump();
  // Not a terminal here: plain progress lines, not a bar.
  EXPECT_NE(out.find("render: "), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(renderCommand, UnknownCameraAndBadSizeAreInputErrors) {
  const fs::path dir = tempDir("badargs");
  {
    tangle::sim::ModelPtr m = tangle::sim::loadModel(kScene);
    char err[512] = "";
    ASSERT_TRUE(mj_saveLastXML((dir / "scene.xml").c_str(), m.get(), err, sizeof err)) << err;
  }
  tangle::plan::writePlan((dir / "plan.json").string(), shortPlan());
  int rc = -1;
  std::string out = capture(quote(TANGLE_BINARY) + " render " + quote(dir.string()) +
                                " --size 160x120 --fps 10 --camera nosuchcam 2>&1",
                            &rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("nosuchcam"), std::string::npos) << out;
  out = capture(quote(TANGLE_BINARY) + " render " + quote(dir.string()) + " --size 160by120 2>&1", &rc);
  EXPECT_EQ(rc, 2) << out;
  out = capture(quote(TANGLE_BINARY) + " render " + quote((dir / "nothere").string()) + " 2>&1", &rc);
  EXPECT_EQ(rc, 2) << out;
}
