// `tangle render DIR [--size WxH] [--fps N] [--camera NAME]`: re-run a solved plan through the
// physics (DIR/plan.json on DIR/scene.xml) and film it: DIR/frames/frame_NNNNN.png,
// DIR/video.mp4 and the verdict DIR/execution.json. The video is written either way; exit 1
// when the verdict fails (a failed run is worth watching, but it is still a failure).
// `tangle execute DIR [--grasp friction|weld]`: the same physics without rendering; writes
// DIR/execution.json and exits 1 when the verdict fails.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <string>

#include "apps/commands.hpp"
#include "planner/scenario.hpp"
#include "render/video.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "exec/executor.hpp"
#include "plan/plan.hpp"
#include "sim/world.hpp"

namespace tangle::apps {
namespace fs = std::filesystem;
namespace {

struct RenderArgs {
  std::string dir;
  std::string size = "640x480";
  double fps = 30;
  std::string camera;
};

std::optional<std::pair<int, int>> parseSize(const std::string& s) {
  static const std::regex re("([0-9]{1,4})x([0-9]{1,4})");
  std::smatch mt;
  if (!std::regex_match(s, mt, re)) return std::nullopt;
  const int w = std::stoi(mt[1].str()), h = std::stoi(mt[2].str());
  if (w < 16 || h < 16 || w > 8192 || h > 8192) return std::nullopt;
  return std::make_pair(w, h);
}

struct Loaded {
  sim::Plan plan;
  std::string scene;
};

Loaded loadRun(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "", "no such folder");
  const std::string planPath = (fs::path(dir) / "plan.json").string();
  if (!fs::is_regular_file(planPath)) throw InputError(planPath, "", "no such file");
  Loaded l{sim::readPlan(planPath), ""};
  const fs::path model(l.plan.model);
  if (model.is_absolute()) throw InputError(planPath, "model", "must be a file name relative to the plan's folder");
  l.scene = (fs::path(dir) / model).string();
  if (!fs::is_regular_file(l.scene)) throw InputError(planPath, "model", "'" + l.scene + "' does not exist");
  return l;
}

void writeJson(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw InputError(path, "", "cannot write");
    f << j.dump(1) << "\n";
    if (!f) throw InputError(path, "", "write failed");
  }
  fs::rename(tmp, path);
}

void printVerdict(const sim::ExecutionResult& r, const std::string& out) {
  double worstArm = 0;
  for (const auto& g : r.tracking)
    if (g.group.ends_with("_arm")) worstArm = std::max(worstArm, g.maxError);
  std::printf("%s: %s — final ring %.2f mm / %.4f rad from the goal, penetration %.2f mm, arm tracking %.4f rad, "
              "ring path deviation %.2f mm; %.2f s simulated in %.2f s -> %s\n",
              r.problem.c_str(), r.passed ? "PASSED" : "FAILED", r.finalPositionError * 1e3, r.finalAngleError,
              r.maxPenetration * 1e3, worstArm, r.ringDeviation * 1e3, r.simTime, r.wallTime, out.c_str());
  for (const std::string& why : r.reasons) std::printf("  - %s\n", why.c_str());
}

int runExecute(const std::string& dir, const std::string& grasp) {
  sim::ExecOptions eo;
  eo.grasp = exec::parseGraspMode(grasp, "command line", "--grasp");
  const Loaded l = loadRun(dir);
  const sim::ExecutionResult r = sim::execute(l.plan, l.scene, eo, nullptr);
  const std::string out = (fs::path(dir) / "execution.json").string();
  writeJson(out, r.toJson());
  printVerdict(r, out);
  return r.passed ? 0 : 1;
}

// Removes frame_NNNNN.png left by an earlier render (nothing else in the folder).
void clearFrames(const fs::path& frames) {
  if (!fs::is_directory(frames)) return;
  static const std::regex re("frame_[0-9]{5,}\\.png");
  for (const auto& e : fs::directory_iterator(frames))
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), re)) fs::remove(e.path());
}

int runRender(const RenderArgs& a) {
  const auto size = parseSize(a.size);
  if (!size) throw InputError("--size", "", "expected WxH with 16..8192 each, got '" + a.size + "'");
  const Loaded l = loadRun(a.dir);

  render::RenderSinkOptions ro;
  ro.width = size->first;
  ro.height = size->second;
  ro.fps = a.fps;
  ro.where = l.scene;
  // --camera, else the scenario's camera, else the scene's close-up camera if it has one, else
  // the free default.
  std::string camera = a.camera;
  if (camera.empty() && !l.plan.scenario.empty()) {
    if (fs::is_regular_file(l.plan.scenario)) {
      const planner::Scenario s = planner::loadScenario(l.plan.scenario);
      if (!s.camera.empty()) {
        sim::ModelPtr m = sim::loadModel(l.scene);
        if (mj_name2id(m.get(), mjOBJ_CAMERA, s.camera.c_str()) < 0)
          throw InputError(s.path, "camera", "the scene has no camera named '" + s.camera + "'");
        camera = s.camera;
      }
    } else {
      std::fprintf(stderr, "tangle: scenario '%s' of the plan not found from here; default camera\n",
                   l.plan.scenario.c_str());
    }
  }
  if (camera.empty()) {
    sim::ModelPtr m = sim::loadModel(l.scene);
    if (mj_name2id(m.get(), mjOBJ_CAMERA, "card_close") >= 0) camera = "card_close";
  }
  ro.camera.cameraName = camera;
  const fs::path frames = fs::path(a.dir) / "frames";
  clearFrames(frames);
  ro.framesDir = frames.string();
  ro.videoPath = (fs::path(a.dir) / "video.mp4").string();
  render::RenderSink sink(ro);

  sim::ExecOptions eo;
  eo.frameRate = a.fps;
  const sim::ExecutionResult r = sim::execute(l.plan, l.scene, eo, &sink);
  const std::string out = (fs::path(a.dir) / "execution.json").string();
  writeJson(out, r.toJson());
  printVerdict(r, out);
  // PNG and video writing run on the sink's writer thread, overlapping the rendering, so the
  // throughput is frames over the wall time of the whole filmed run (physics included).
  const int n = std::max(1, sink.frames());
  std::printf("%d frames %dx%d at %g fps -> %s, %s/frame_*.png in %.1f s, %.1f frames/s (per frame: render %.1f ms; "
              "writer thread png %.1f ms, encode %.1f ms; waited for the writer %.1f ms)\n",
              sink.frames(), ro.width, ro.height, a.fps, ro.videoPath.c_str(), ro.framesDir.c_str(), sink.wallSeconds(),
              sink.wallSeconds() > 0 ? sink.frames() / sink.wallSeconds() : 0.0, 1e3 * sink.renderSeconds() / n,
              1e3 * sink.pngSeconds() / n, 1e3 * sink.encodeSeconds() / n, 1e3 * sink.waitSeconds() / n);
  return r.passed ? 0 : 1;  // the video is written either way: a failed run is worth watching
}

}  // namespace

int renderRunDir(const std::string& dir, const std::string& size, double fps, const std::string& camera) {
  RenderArgs a;
  a.dir = dir;
  a.size = size;
  a.fps = fps;
  a.camera = camera;
  return runRender(a);
}

void addRenderCommands(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* render = app.add_subcommand("render", "execute a solved plan in physics and film it (frames, video.mp4)");
  render->add_option("dir", a->dir, "run folder with plan.json and scene.xml")->required();
  render->add_option("--size", a->size, "image size WxH")->capture_default_str();
  render->add_option("--fps", a->fps, "frames per simulated second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 240.0));
  render->add_option("--camera", a->camera, "model camera (default: card_close if the scene has it)");
  render->callback([a] {
    const int rc = runRender(*a);
    if (rc) throw CLI::RuntimeError(rc);
  });

  auto dir = std::make_shared<std::string>();
  auto grasp = std::make_shared<std::string>("friction");
  auto* exec = app.add_subcommand("execute", "execute a solved plan in physics; exit 1 if the verdict fails");
  exec->add_option("dir", *dir, "run folder with plan.json and scene.xml")->required();
  exec->add_option("--grasp", *grasp, "friction (the fingers hold the ring by contact) or weld")->capture_default_str();
  exec->callback([dir, grasp] {
    const int rc = runExecute(*dir, *grasp);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tangle::apps
