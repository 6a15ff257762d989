// Off-screen rendering: sizes, colours, row order, cameras, geom groups, PNG round trip, and the
// `tangle snapshot` command.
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
#include <vector>

#include "render/png_writer.hpp"
#include "render/renderer.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using tangle::InputError;
using tangle::render::CameraSpec;
using tangle::render::Image;
using tangle::render::OffscreenRenderer;

namespace {

using testutil::slurp;

const std::string kFixture = std::string(TANGLE_SOURCE_DIR) + "/tests/fixtures/render_colors.xml";

struct Loaded {
  tangle::sim::ModelPtr model;
  tangle::sim::DataPtr data;
};

Loaded loadFixture() {
  Loaded l;
  l.model = tangle::sim::loadModel(kFixture);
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
