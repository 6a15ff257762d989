// Off-screen rendering: sizes, colours, row order, cameras, geom groups, quality presets, recorded
// scenes and renderers on several threads, PNG round trip, and the `tangle snapshot` command.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "render/antialias.hpp"
#include "render/png_writer.hpp"
#include "render/quality.hpp"
#include "render/renderer.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using tangle::InputError;
using tangle::render::CameraSpec;
using tangle::render::Image;
using tangle::render::FrameScene;
using tangle::render::OffscreenRenderer;
using tangle::render::RenderQuality;
using tangle::render::SceneRecorder;

namespace {

using testutil::slurp;

const std::string kFixture = std::string(TANGLE_SOURCE_DIR) + "/tests/fixtures/render_colors.xml";
// A red box on a reflective floor under a shadow-casting sun; the model asks for no shadows and
// no multisampling (tests/fixtures/render_quality.xml).
const std::string kQualityFixture = std::string(TANGLE_SOURCE_DIR) + "/tests/fixtures/render_quality.xml";

struct Loaded {
  tangle::sim::ModelPtr model;
  tangle::sim::DataPtr data;
};

Loaded loadFixture(const std::string& path = kFixture) {
  Loaded l;
  l.model = tangle::sim::loadModel(path);
  l.data = tangle::sim::makeData(l.model.get());
  mj_forward(l.model.get(), l.data.get());
  return l;
}

enum class Hue { Red, Green, Blue };

bool isHue(const unsigned char* p, Hue h) {
  const int r = p[0], g = p[1], b = p[2];
  switch (h) {
    case Hue::Red: return r > 80 && r > 2 * g && r > 2 * b;
    case Hue::Green: return g > 80 && g > 2 * r && g > 2 * b;
    case Hue::Blue: return b > 80 && b > 2 * r && b > 2 * g;
  }
  return false;
}

// Pixels of hue h in rows [y0, y1).
int countHue(const Image& img, Hue h, int y0 = 0, int y1 = -1) {
  if (y1 < 0) y1 = img.height;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < img.width; ++x)
      n += isHue(&img.rgb[(static_cast<size_t>(y) * img.width + x) * 3], h);
  return n;
}

double variance(const Image& img) {
  double sum = 0, sum2 = 0;
  for (unsigned char c : img.rgb) {
    sum += c;
    sum2 += static_cast<double>(c) * c;
  }
  const double n = static_cast<double>(img.rgb.size());
  return sum2 / n - (sum / n) * (sum / n);
}

const unsigned char* pixel(const Image& img, int x, int y) {
  return &img.rgb[(static_cast<size_t>(y) * img.width + x) * 3];
}

// What the quality fixture's picture shows (320x240, camera "side"):
struct Effects {
  int shadow = 0;      // dark grey pixels: floor in the box's shadow (lit floor is mid grey)
  int reflection = 0;  // pink pixels: the red box mirrored in the grey floor
  int blended = 0;     // in the right upper part (box edge on lit floor, no shadow, no mirror
                       // image): pixels equal to fewer than 2 of their 4 neighbours, i.e. colours
                       // mixed at an anti-aliased edge (an aliased edge is a staircase of pure colours)
};

Effects effects(const Image& img) {
  auto same = [](const unsigned char* p, const unsigned char* q) {
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
  };
  Effects e;
  for (int y = 1; y + 1 < img.height; ++y)
    for (int x = 1; x + 1 < img.width; ++x) {
      const unsigned char* p = pixel(img, x, y);
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      e.shadow += hi < 100 && lo > 20 && hi - lo < 12;
      e.reflection += p[0] > p[1] + 40 && p[1] > 90 && p[2] > 90;
      if (x >= img.width / 2 && y < img.height * 5 / 8) {
        const int equal = same(p, pixel(img, x - 1, y)) + same(p, pixel(img, x + 1, y)) +
                          same(p, pixel(img, x, y - 1)) + same(p, pixel(img, x, y + 1));
        e.blended += equal < 2;
      }
    }
  return e;
}

// Thresholds between "has it" and "has it not", from pictures at 320x240: shadow ~2200-2600
// pixels vs 0, mirror image ~5500 vs < 60 (edge blends), blended edge pixels 170-200 vs < 25.
bool hasShadow(const Effects& e) { return e.shadow > 1000; }
bool hasReflection(const Effects& e) { return e.reflection > 1000; }
bool hasAntiAliasing(const Effects& e) { return e.blended > 80; }

fs::path tempDir() {
  fs::path dir = fs::temp_directory_path() / ("tangle_test_render_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

struct RunResult {
  int exitCode;
  std::string out, err;
};

RunResult runTangle(const std::string& args) {
  const fs::path dir = tempDir();
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + TANGLE_BINARY + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

int lineCount(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(renderImage, SizeAsRequestedAndNotBlank) {
  Loaded l = loadFixture();
  for (auto [w, h] : {std::pair{320, 240}, std::pair{160, 100}}) {
    OffscreenRenderer r(l.model.get(), w, h);
    const Image img = r.render(l.data.get(), CameraSpec{});
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.height, h);
    ASSERT_EQ(img.rgb.size(), static_cast<size_t>(w) * h * 3);
    EXPECT_GT(variance(img), 100.0) << w << "x" << h;
  }
}

TEST(renderImage, DefaultCameraShowsRedAndBlueGeoms) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 320, 240);
  const Image img = r.render(l.data.get(), CameraSpec{});
  const int total = img.width * img.height;
  EXPECT_GT(countHue(img, Hue::Red), total / 200);
  EXPECT_GT(countHue(img, Hue::Blue), total / 400);
}

TEST(renderImage, NamedCameraRowsTopToBottom) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 320, 240);
  const Image img = r.render(l.data.get(), CameraSpec::named("front"));
  const int half = img.height / 2;
  const int redTop = countHue(img, Hue::Red, 0, half), redBottom = countHue(img, Hue::Red, half);
  const int blueTop = countHue(img, Hue::Blue, 0, half),
            blueBottom = countHue(img, Hue::Blue, half);
  EXPECT_GT(redTop, 1000);  // box of 0.5 m at 3 m: ~ 50x50 px
  EXPECT_EQ(redBottom, 0);
  EXPECT_GT(blueBottom, 300);
  EXPECT_EQ(blueTop, 0);
}

TEST(renderImage, FreeCameraFieldsAreUsed) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 160, 100);
  CameraSpec away;
  away.lookat = {0, 0, 1.1};
  away.distance = 50.0;  // far away: the red box shrinks to a few pixels
  CameraSpec close = away;
  close.distance = 1.5;
  const int far = countHue(r.render(l.data.get(), away), Hue::Red);
  const int near = countHue(r.render(l.data.get(), close), Hue::Red);
  EXPECT_GT(near, 10 * std::max(far, 1));
}

TEST(renderImage, UnknownCameraThrowsInputError) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 160, 100, "fixture.xml");
  try {
    r.render(l.data.get(), CameraSpec::named("nope"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "fixture.xml");
    EXPECT_EQ(e.field(), "camera 'nope'");
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(renderImage, CollisionGroupHiddenByDefault) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 320, 240);
  EXPECT_TRUE(r.geomGroupVisible(0));
  EXPECT_TRUE(r.geomGroupVisible(2));
  EXPECT_FALSE(r.geomGroupVisible(3));
  EXPECT_EQ(countHue(r.render(l.data.get(), CameraSpec::named("front")), Hue::Green), 0);
  r.setGeomGroupVisible(3, true);
  EXPECT_GT(countHue(r.render(l.data.get(), CameraSpec::named("front")), Hue::Green), 200);
}

TEST(renderImage, LargerThanModelOffscreenBufferUsesPrivateCopy) {
  Loaded l = loadFixture();
  ASSERT_EQ(l.model->vis.global.offwidth, 640);
  OffscreenRenderer r(l.model.get(), 800, 600);
  const Image img = r.render(l.data.get(), CameraSpec::named("front"));
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 600);
  EXPECT_GT(countHue(img, Hue::Red, 0, 300), 1000);
  EXPECT_EQ(l.model->vis.global.offwidth, 640);  // caller's model untouched
  EXPECT_EQ(l.model->vis.global.offheight, 480);
}

TEST(renderImage, OverlayTextChangesTopLeftOnly) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 320, 240);
  const Image plain = r.render(l.data.get(), CameraSpec::named("front"));
  const Image text = r.render(l.data.get(), CameraSpec::named("front"), {"frame 12", "t = 0.40 s"});
  int changedTopLeft = 0, changedElsewhere = 0;
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width; ++x) {
      const size_t i = (static_cast<size_t>(y) * plain.width + x) * 3;
      const bool diff = plain.rgb[i] != text.rgb[i] || plain.rgb[i + 1] != text.rgb[i + 1] ||
                        plain.rgb[i + 2] != text.rgb[i + 2];
      (x < plain.width / 2 && y < plain.height / 3 ? changedTopLeft : changedElsewhere) += diff;
    }
  EXPECT_GT(changedTopLeft, 50);
  EXPECT_EQ(changedElsewhere, 0);
}

TEST(renderImage, ReusableAndDeterministic) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 160, 100);
  const Image a = r.render(l.data.get(), CameraSpec::named("front"));
  for (int i = 0; i < 5; ++i) r.render(l.data.get(), CameraSpec{});
  const Image b = r.render(l.data.get(), CameraSpec::named("front"));
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(renderImage, TimingAt640x480) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 640, 480);
  std::vector<double> ms;
  for (int i = 0; i < 21; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(l.data.get(), CameraSpec::named("front"));
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  std::printf("render 640x480 median over %zu frames: %.1f ms\n", ms.size(), median);
  RecordProperty("median_ms_640x480", std::to_string(median));
}

TEST(renderQuality, PresetsByName) {
  const auto& names = tangle::render::renderQualityNames();
  ASSERT_EQ(names, (std::vector<std::string>{"draft", "default", "high"}));
  for (const std::string& n : names) EXPECT_EQ(tangle::render::renderQuality(n).name, n);
  // The contract of each preset (docs/rendering.md): draft drops shadows and anti-aliasing, the
  // default keeps both, high is the look of the scene before the presets.
  const RenderQuality draft = tangle::render::renderQuality("draft");
  EXPECT_FALSE(draft.shadows());
  EXPECT_EQ(draft.samples, 0);
  EXPECT_FALSE(draft.antiAliased());
  const RenderQuality normal = tangle::render::renderQuality("default");
  EXPECT_TRUE(normal.shadows());
  EXPECT_TRUE(normal.antiAliased());
  const RenderQuality high = tangle::render::renderQuality("high");
  EXPECT_EQ(high.shadowSize, 4096);
  EXPECT_EQ(high.samples, 4);
  EXPECT_FALSE(high.smoothEdges);
  EXPECT_TRUE(high.reflection);
  EXPECT_TRUE(high.skybox);
  EXPECT_EQ(high.slices, 0);  // the model's facets
  EXPECT_EQ(high.stacks, 0);
  EXPECT_EQ(high.boxQuads, 0);
  EXPECT_EQ(high.x264Preset, "medium");
  try {
    tangle::render::renderQuality("ultra");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--quality");
    EXPECT_NE(std::string(e.what()).find("'ultra'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("draft, default, high"), std::string::npos) << e.what();
  }
}

TEST(renderQuality, PicturesShowWhatEachPresetPromises) {
  Loaded l = loadFixture(kQualityFixture);
  // Without a quality the model's own settings: no shadow map, no multisampling, a mirror floor.
  {
    OffscreenRenderer r(l.model.get(), 320, 240, "fixture");
    const Effects e = effects(r.render(l.data.get(), CameraSpec::named("side")));
    EXPECT_FALSE(hasShadow(e)) << e.shadow;
    EXPECT_FALSE(hasAntiAliasing(e)) << e.blended;
    EXPECT_TRUE(hasReflection(e)) << e.reflection;
  }
  for (const std::string& name : tangle::render::renderQualityNames()) {
    const RenderQuality q = tangle::render::renderQuality(name);
    OffscreenRenderer r(l.model.get(), 320, 240, "fixture", q);
    const Effects e = effects(r.render(l.data.get(), CameraSpec::named("side")));
    EXPECT_EQ(hasShadow(e), q.shadows()) << name << ": " << e.shadow << " shadow pixels";
    EXPECT_EQ(hasAntiAliasing(e), q.antiAliased()) << name << ": " << e.blended << " blended pixels";
    EXPECT_EQ(hasReflection(e), q.reflection) << name << ": " << e.reflection << " mirror pixels";
  }
  EXPECT_EQ(l.model->vis.quality.shadowsize, 0);  // the caller's model untouched
  EXPECT_EQ(l.model->vis.quality.offsamples, 0);
}

TEST(renderSmoothEdges, BlendsStairsLeavesFlatAreasAndStraightEdges) {
  // A dark half-plane below a line of slope 1/3 (an aliased staircase), on white.
  Image img{48, 32, std::vector<unsigned char>(48 * 32 * 3, 255)};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (3 * y > x + 24) std::fill_n(&img.rgb[(static_cast<size_t>(y) * img.width + x) * 3], 3, 0);
  const Image out = tangle::render::smoothEdges(img);
  ASSERT_EQ(out.width, img.width);
  ASSERT_EQ(out.height, img.height);
  int grey = 0, changedAway = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const unsigned char v = *pixel(out, x, y);
      grey += v > 20 && v < 235;
      // Farther than 2 px (vertically) from the line: untouched.
      if (std::abs(3 * y - (x + 24)) > 6) changedAway += v != *pixel(img, x, y);
    }
  EXPECT_GT(grey, 30);  // the stairs became a ramp of greys
  EXPECT_EQ(changedAway, 0);
  // Flat and vertical: nothing to smooth.
  Image flat{16, 16, std::vector<unsigned char>(16 * 16 * 3, 90)};
  EXPECT_EQ(tangle::render::smoothEdges(flat).rgb, flat.rgb);
  Image bars = flat;
  for (int y = 0; y < 16; ++y) std::fill_n(&bars.rgb[(static_cast<size_t>(y) * 16 + 8) * 3], 8 * 3, 250);
  EXPECT_EQ(tangle::render::smoothEdges(bars).rgb, bars.rgb);
  EXPECT_THROW(tangle::render::smoothEdges(Image{4, 4, std::vector<unsigned char>(5)}), std::invalid_argument);
}

TEST(renderScene, RecordedSceneRendersLikeTheState) {
  Loaded l = loadFixture();
  OffscreenRenderer r(l.model.get(), 160, 100);
  const Image direct = r.render(l.data.get(), CameraSpec::named("front"));
  SceneRecorder rec(l.model.get());
  FrameScene scene;
  rec.record(l.data.get(), CameraSpec::named("front"), scene);
  EXPECT_EQ(r.render(scene).rgb, direct.rgb);
  // The scene is a copy: moving the sphere afterwards changes neither it nor its picture.
  l.data->qpos[0] = 0.8;
  mj_forward(l.model.get(), l.data.get());
  EXPECT_EQ(r.render(scene).rgb, direct.rgb);
  EXPECT_NE(r.render(l.data.get(), CameraSpec::named("front")).rgb, direct.rgb);
  // Geom groups are the recorder's: the collision box appears in a scene recorded with group 3.
  rec.setGeomGroupVisible(3, true);
  rec.record(l.data.get(), CameraSpec::named("front"), scene);
  EXPECT_GT(countHue(r.render(scene), Hue::Green), 50);
  EXPECT_THROW(rec.record(l.data.get(), CameraSpec::named("nope"), scene), InputError);
}

TEST(renderScene, RenderersOnTwoThreadsMatchOneThread) {
  // Scenes recorded on this thread, drawn by two renderers with their own GL contexts at the
  // same time: the same pixels as one renderer drawing them all.
  Loaded l = loadFixture(kQualityFixture);
  const RenderQuality q = tangle::render::renderQuality("default");
  SceneRecorder rec(l.model.get());
  std::vector<FrameScene> scenes(6);
  const int box = mj_name2id(l.model.get(), mjOBJ_GEOM, "red_box");
  for (size_t k = 0; k < scenes.size(); ++k) {
    l.model->geom_pos[3 * box] = -0.3 + 0.12 * static_cast<double>(k);
    mj_forward(l.model.get(), l.data.get());
    rec.record(l.data.get(), CameraSpec::named("side"), scenes[k]);
  }
  std::vector<Image> reference;
  {
    OffscreenRenderer r(l.model.get(), 160, 120, "fixture", q);
    for (const FrameScene& s : scenes) reference.push_back(r.render(s));
  }
  for (size_t k = 1; k < reference.size(); ++k) EXPECT_NE(reference[k].rgb, reference[k - 1].rgb);
  std::vector<Image> got(scenes.size());
  std::vector<std::string> errors(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      try {
        OffscreenRenderer r(l.model.get(), 160, 120, "fixture", q);
        for (size_t k = static_cast<size_t>(t); k < scenes.size(); k += 2) got[k] = r.render(scenes[k]);
      } catch (const std::exception& e) {
        errors[static_cast<size_t>(t)] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  for (const std::string& e : errors) EXPECT_EQ(e, "");
  for (size_t k = 0; k < scenes.size(); ++k) EXPECT_EQ(got[k].rgb, reference[k].rgb) << "frame " << k;
}

TEST(renderPng, RoundTripIsBitExact) {
  Image img;
  img.width = 37;
  img.height = 11;
  img.rgb.resize(37 * 11 * 3);
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<unsigned char>(i * 7 + i / 3);
  const std::string path = (tempDir() / "roundtrip.png").string();
  tangle::render::writePng(path, img);
  const Image back = tangle::render::readPng(path);
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(renderPng, ErrorsAreInputErrors) {
  Image img{2, 2, std::vector<unsigned char>(12, 0)};
  EXPECT_THROW(tangle::render::writePng("/nonexistent-dir/x.png", img), InputError);
  EXPECT_THROW(tangle::render::readPng("/nonexistent-dir/x.png"), InputError);
  const std::string notPng = (tempDir() / "not.png").string();
  std::ofstream(notPng) << "hello";
  EXPECT_THROW(tangle::render::readPng(notPng), InputError);
  Image bad{3, 3, std::vector<unsigned char>(5, 0)};
  EXPECT_THROW(tangle::render::writePng((tempDir() / "bad.png").string(), bad), InputError);
}

TEST(renderSnapshot, WritesPngOfRequestedSize) {
  const std::string out = (tempDir() / "snap.png").string();
  fs::remove(out);
  const RunResult r = runTangle("snapshot '" + kFixture + "' '" + out + "' --size 200x150 --camera front");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "wrote " + out + " (200x150)\n");
  const Image img = tangle::render::readPng(out);
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(img.height, 150);
  EXPECT_GT(countHue(img, Hue::Red, 0, 75), 100);
}

TEST(renderSnapshot, DefaultSizeKeyRingAndFreeCamera) {
  const std::string out = (tempDir() / "snap_default.png").string();
  RunResult r = runTangle("snapshot '" + kFixture + "' '" + out +
                          "' --key shifted --ring 0,0,0.25,2,0,0,0 --lookat 0,0,0.6 "
                          "--distance 4 --azimuth 90 --elevation -10");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image img = tangle::render::readPng(out);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 480);
  r = runTangle("snapshot '" + kFixture + "' '" + out + "' --qpos 0,0,0.25,1,0,0,0");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(renderSnapshot, BadInputExitsTwoWithOneLine) {
  const std::string out = (tempDir() / "bad.png").string();
  const std::vector<std::string> cases = {
      "snapshot '" + kFixture + "' '" + out + "' --size 640",
      "snapshot '" + kFixture + "' '" + out + "' --size 0x480",
      "snapshot '" + kFixture + "' '" + out + "' --size axb",
      "snapshot /nonexistent/model.xml '" + out + "'",
      "snapshot '" + kFixture + "' '" + out + "' --camera nope",
      "snapshot '" + kFixture + "' '" + out + "' --key nope",
      "snapshot '" + kFixture + "' '" + out + "' --qpos 1,2,3",
      "snapshot '" + kFixture + "' '" + out + "' --ring 0,0,0,0,0,0,0",
      "snapshot '" + kFixture + "' '" + out + "' --ring 0,0,0,nan,0,0,1",
      "snapshot '" + kFixture + "' '" + out + "' --ring 0,0,0,1",
      "snapshot '" + kFixture + "' '" + out + "' --camera front --distance 3",
  };
  for (const std::string& args : cases) {
    const RunResult r = runTangle(args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
  const RunResult q = runTangle("snapshot '" + kFixture + "' '" + out + "' --qpos 1,2,3");
  EXPECT_NE(q.err.find("--qpos"), std::string::npos) << q.err;
  EXPECT_NE(q.err.find("3"), std::string::npos) << q.err;
  EXPECT_NE(q.err.find("nq = 7"), std::string::npos) << q.err;
}

TEST(renderSnapshot, RingBodyRequired) {
  const fs::path dir = tempDir();
  const std::string model = (dir / "noring.xml").string();
  std::ofstream(model) << "<mujoco><worldbody><geom type='sphere' size='0.1'/></worldbody></mujoco>";
  const RunResult r = runTangle("snapshot '" + model + "' '" + (dir / "x.png").string() +
                                "' --ring 0,0,0,1,0,0,0");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("ring"), std::string::npos) << r.err;
}
