// Video output (render/video): ffmpeg pipe, frame PNGs, the render pipeline's frame order across
// render threads, and `tangle render` on a short run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "render/png_writer.hpp"
#include "render/quality.hpp"
#include "render/video.hpp"
#include "sim/error.hpp"
#include "plan/plan.hpp"
#include "sim/world.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using tangle::InputError;
using testutil::slurp;
using tangle::render::Image;
using tangle::render::VideoWriter;

namespace {

const std::string kScene = std::string(TANGLE_SOURCE_DIR) + "/models/scene.xml";
const std::string kColors = std::string(TANGLE_SOURCE_DIR) + "/tests/fixtures/render_colors.xml";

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

// DIR/scene.xml for shortPlan(): the scene model as one file.
void writeScene(const fs::path& dir) {
  tangle::sim::ModelPtr m = tangle::sim::loadModel(kScene);
  char err[512] = "";
  ASSERT_TRUE(mj_saveLastXML((dir / "scene.xml").c_str(), m.get(), err, sizeof err)) << err;
}

// Every frame of a video decoded to RGB (ffmpeg), w x h each.
std::vector<Image> decodeVideo(const fs::path& video, int w, int h) {
  const std::string raw = capture("ffmpeg -v error -i '" + video.string() + "' -f rawvideo -pix_fmt rgb24 -");
  const size_t bytes = static_cast<size_t>(w) * h * 3;
  std::vector<Image> frames;
  for (size_t at = 0; at + bytes <= raw.size(); at += bytes) {
    Image img{w, h, {}};
    img.rgb.assign(raw.begin() + static_cast<long>(at), raw.begin() + static_cast<long>(at + bytes));
    frames.push_back(std::move(img));
  }
  return frames;
}

double meanAbsDiff(const Image& a, const Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(static_cast<int>(a.rgb[i]) - static_cast<int>(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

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
  EXPECT_THROW(VideoWriter((dir / "c.mp4").string(), 32, 32, 5, "fast; rm -rf x"), InputError);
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

// The pipeline on its own: frames of a moving sphere given to a RenderSink with two render
// threads, every even frame held back on its render thread so that odd frames finish first.
// Each PNG must be exactly the picture of its own state, and the video must show them in order.
// Hands `sink` frame k of n: the state in `d` (after mj_forward), at 10 frames/s.
static void feedFrame(tangle::render::RenderSink& sink, const mjModel* m, mjData* d, int k, int n) {
  tangle::sim::FrameInfo fi;
  fi.m = m;
  fi.d = d;
  fi.frameIndex = k;
  fi.frameCount = n;
  fi.time = k / 10.0;
  sink.frame(fi);
}

TEST(renderSink, FramesStayInOrderAcrossRenderThreads) {
  using namespace tangle;
  const fs::path dir = tempDir("sink");
  sim::ModelPtr model = sim::loadModel(kColors);
  const mjModel* m = model.get();
  sim::DataPtr data = sim::makeData(m);
  const int w = 96, h = 64, n = 12;
  const render::RenderQuality quality = render::renderQuality("default");
  auto place = [&](int k) {
    data->qpos[0] = -0.9 + 0.15 * k;  // the sphere ("ring", free joint) slides along x
    mj_forward(m, data.get());
  };
  std::vector<Image> reference;
  {
    render::OffscreenRenderer r(m, w, h, "fixture", quality);
    for (int k = 0; k < n; ++k) {
      place(k);
      reference.push_back(r.render(data.get(), render::CameraSpec::named("front")));
    }
  }
  for (int k = 1; k < n; ++k) ASSERT_GT(meanAbsDiff(reference[k], reference[k - 1]), 0.5) << k;

  render::RenderSinkOptions o;
  o.width = w;
  o.height = h;
  o.fps = 10;
  o.camera = render::CameraSpec::named("front");
  o.quality = quality;
  o.renderThreads = 2;
  o.framesDir = (dir / "frames").string();
  o.videoPath = (dir / "v.mp4").string();
  o.progress = false;
  o.where = kColors;
  o.afterRender = [](int index) {
    if (index % 2 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(60));
  };
  render::RenderSink sink(o);
  for (int k = 0; k < n; ++k) {
    place(k);
    feedFrame(sink, m, data.get(), k, n);
  }
  sink.finish();
  EXPECT_EQ(sink.frames(), n);
  EXPECT_EQ(sink.renderThreads(), 2);

  for (int k = 0; k < n; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    EXPECT_EQ(render::readPng((dir / "frames" / name).string()).rgb, reference[k].rgb) << name;
  }
  const std::vector<Image> video = decodeVideo(dir / "v.mp4", w, h);
  ASSERT_EQ(static_cast<int>(video.size()), n);
  for (int k = 0; k < n; ++k) {  // H.264 is lossy: frame k is nearest to picture k
    int best = 0;
    for (int j = 1; j < n; ++j)
      if (meanAbsDiff(video[k], reference[j]) < meanAbsDiff(video[k], reference[best])) best = j;
    EXPECT_EQ(best, k) << "video frame " << k;
  }
}

// Record-ahead (the physics runs ahead of the renders by up to recordAheadBytes of scenes) and
// lockstep (one scene waiting) give the same PNGs, byte for byte, and the same video frames. In
// the record-ahead run frame 0's render thread is held until every frame is recorded, so the
// queue must hold them: a sink that still tied the physics to the renders would hang there (the
// ctest timeout fails it) or fail the queue checks; one that dropped or reordered scenes fails
// the picture checks.
TEST(renderSink, RecordAheadGivesTheSameFramesAsLockstep) {
  using namespace tangle;
  sim::ModelPtr model = sim::loadModel(kColors);
  const mjModel* m = model.get();
  sim::DataPtr data = sim::makeData(m);
  const int w = 96, h = 64, n = 14;
  struct Result {
    std::vector<Image> png, video;
    size_t queueFrames = 0, peakBytes = 0;
  };
  auto film = [&](const std::string& name, size_t recordAheadBytes, bool holdFrameZero) {
    const fs::path dir = tempDir(name);
    render::RenderSinkOptions o;
    o.width = w;
    o.height = h;
    o.fps = 10;
    o.camera = render::CameraSpec::named("front");
    o.quality = render::renderQuality("default");
    o.renderThreads = 2;
    o.framesDir = (dir / "frames").string();
    o.videoPath = (dir / "v.mp4").string();
    o.progress = false;
    o.where = kColors;
    o.recordAheadBytes = recordAheadBytes;
    std::mutex mu;
    std::condition_variable cv;
    bool allRecorded = false;
    if (holdFrameZero)
      o.afterRender = [&](int index) {
        if (index != 0) return;
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return allRecorded; });
      };
    render::RenderSink sink(o);
    for (int k = 0; k < n; ++k) {
      data->qpos[0] = -0.9 + 0.13 * k;  // the sphere ("ring", free joint) slides along x
      mj_forward(m, data.get());
      feedFrame(sink, m, data.get(), k, n);
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      allRecorded = true;
    }
    cv.notify_all();
    sink.finish();
    Result r;
    for (int k = 0; k < n; ++k) {
      char file[32];
      std::snprintf(file, sizeof file, "frame_%05d.png", k);
      r.png.push_back(render::readPng((dir / "frames" / file).string()));
    }
    r.video = decodeVideo(dir / "v.mp4", w, h);
    r.queueFrames = sink.recordAheadFrames();
    r.peakBytes = sink.peakRecordedBytes();
    return r;
  };
  const Result lockstep = film("lockstep", 0, false);
  const Result ahead = film("ahead", render::kDefaultRecordAheadBytes, true);
  EXPECT_EQ(lockstep.queueFrames, 1u);
  EXPECT_GE(ahead.queueFrames, static_cast<size_t>(n));
  // Frame 0 held: the image window (at most 2 per render thread + 2 = 6 frames past the last
  // one written) keeps frames 6.. queued while the physics records on.
  EXPECT_GE(ahead.peakBytes, 6 * lockstep.peakBytes);
  ASSERT_EQ(lockstep.video.size(), static_cast<size_t>(n));
  ASSERT_EQ(ahead.video.size(), static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(ahead.png[k].rgb, lockstep.png[k].rgb) << "frame " << k;
    EXPECT_EQ(ahead.video[k].rgb, lockstep.video[k].rgb) << "video frame " << k;
    if (k > 0) {
      EXPECT_GT(meanAbsDiff(lockstep.png[k], lockstep.png[k - 1]), 0.5) << "frame " << k;
    }
  }
}

TEST(renderSink, RenderThreadErrorsReachTheCaller) {
  using namespace tangle;
  const fs::path dir = tempDir("sinkerror");
  // A folder where frame 3's PNG should go: writing it fails on a render thread.
  fs::create_directories(dir / "frames" / "frame_00003.png");
  sim::ModelPtr model = sim::loadModel(kColors);
  sim::DataPtr data = sim::makeData(model.get());
  mj_forward(model.get(), data.get());
  render::RenderSinkOptions o;
  o.width = 64;
  o.height = 48;
  o.quality = render::renderQuality("draft");
  o.renderThreads = 2;
  o.framesDir = (dir / "frames").string();
  o.progress = false;
  render::RenderSink sink(o);
  auto run = [&] {
    for (int k = 0; k < 40; ++k) {
      sim::FrameInfo fi;
      fi.m = model.get();
      fi.d = data.get();
      fi.frameIndex = k;
      fi.frameCount = 40;
      sink.frame(fi);
    }
    sink.finish();
  };
  try {
    run();
    ADD_FAILURE() << "the failed PNG was not reported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame_00003.png"), std::string::npos) << e.what();
  }
  render::RenderSinkOptions tooMany;
  tooMany.renderThreads = render::kMaxRenderThreads + 1;
  EXPECT_THROW(render::RenderSink{tooMany}, InputError);
}

TEST(renderCommand, ShortRunGivesFramesAndAVideo) {
  const fs::path dir = tempDir("run");
  ASSERT_NO_FATAL_FAILURE(writeScene(dir));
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
  // 1.5 s of plan + 1 s settle (ExecOptions::settleTime) at 10 fps: t = 0, 0.1, ..., 2.5.
  const int expected = 26;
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
  EXPECT_NE(out.find("quality default"), std::string::npos) << out;
  // Not a terminal here: plain progress lines, not a bar.
  EXPECT_NE(out.find("render: "), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

// The same plan gives the same frames and the same video whatever the number of render threads
// (frames rendered on other GL contexts, finished out of turn, reassembled in order), and
// `--frame K --out` gives frame K's picture.
TEST(renderCommand, SameFramesAndVideoWhateverTheRenderThreads) {
  const fs::path base = tempDir("threads");
  ASSERT_NO_FATAL_FAILURE(writeScene(base));
  tangle::plan::writePlan((base / "plan.json").string(), shortPlan());
  const int w = 160, h = 120, expected = 26;  // 1.5 s of plan + 1 s settle at 10 fps
  std::vector<std::vector<std::string>> pngs;  // per thread count, the PNG bytes of each frame
  std::vector<std::vector<Image>> videos;
  for (int threads : {1, 2, 3}) {
    const fs::path dir = base / ("t" + std::to_string(threads));
    fs::create_directories(dir);
    fs::copy_file(base / "scene.xml", dir / "scene.xml");
    fs::copy_file(base / "plan.json", dir / "plan.json");
    int rc = -1;
    const std::string out = capture(quote(TANGLE_BINARY) + " render " + quote(dir.string()) + " --size 160x120 --fps 10" +
                                        " --render-threads " + std::to_string(threads) + " 2>&1",
                                    &rc);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_NE(out.find(std::to_string(threads) + " render threads"), std::string::npos) << out;
    std::vector<std::string> frames;
    for (int k = 0; k < expected; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", k);
      frames.push_back(slurp(dir / "frames" / name));
      ASSERT_FALSE(frames.back().empty()) << name;
    }
    pngs.push_back(frames);
    videos.push_back(decodeVideo(dir / "video.mp4", w, h));
    ASSERT_EQ(static_cast<int>(videos.back().size()), expected);
  }
  // The frames differ from each other (the arm moves), so a shuffled order could not pass.
  EXPECT_NE(pngs[0][0], pngs[0][15]);
  for (size_t t = 1; t < pngs.size(); ++t) {
    for (int k = 0; k < expected; ++k) {
      EXPECT_EQ(pngs[t][k], pngs[0][k]) << "frame " << k << " with " << t + 1 << " render threads";
      EXPECT_EQ(videos[t][k].rgb, videos[0][k].rgb) << "video frame " << k << " with " << t + 1 << " render threads";
    }
  }
  int rc = -1;
  const fs::path one = base / "frame15.png";
  const std::string out = capture(quote(TANGLE_BINARY) + " render " + quote((base / "t2").string()) +
                                      " --size 160x120 --fps 10 --frame 15 --out " + quote(one.string()) + " 2>&1",
                                  &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(tangle::render::readPng(one.string()).rgb,
            tangle::render::readPng((base / "t1" / "frames" / "frame_00015.png").string()).rgb);
  const std::string beyond = capture(quote(TANGLE_BINARY) + " render " + quote((base / "t2").string()) +
                                         " --size 160x120 --fps 10 --frame 26 --out " + quote(one.string()) + " 2>&1",
                                     &rc);
  EXPECT_EQ(rc, 2) << beyond;
  EXPECT_NE(beyond.find("--frame"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find("26 frames"), std::string::npos) << beyond;
}

TEST(renderCommand, UnknownCameraAndBadSizeAreInputErrors) {
  const fs::path dir = tempDir("badargs");
  ASSERT_NO_FATAL_FAILURE(writeScene(dir));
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
  out = capture(quote(TANGLE_BINARY) + " render " + quote(dir.string()) + " --quality ultra 2>&1", &rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--quality"), std::string::npos) << out;
  EXPECT_NE(out.find("'ultra'"), std::string::npos) << out;
  out = capture(quote(TANGLE_BINARY) + " render " + quote(dir.string()) + " --render-threads 9 2>&1", &rc);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(out.find("--render-threads"), std::string::npos) << out;
}
