// `tangle render DIR [--size WxH] [--fps N] [--camera NAME] [--quality draft|default|high]
// [--render-threads N] [--record-ahead-mb M] [--shadow-size N] [--samples N] [--reflection on|off] [--smooth-edges on|off]`:
// re-run a solved plan through the physics (DIR/plan.json on DIR/scene.xml) and film it:
// DIR/frames/frame_NNNNN.png, DIR/video.mp4, the verdict DIR/execution.json and the frame rate
// and CPU per stage DIR/render.json. The video is written either way; exit 1 when the verdict
// fails (a failed run is worth watching, but it is still a failure).
// `--frame K --out PNG`: only frame K (the same picture as frame_K.png of a whole render), nothing
// else written.
// `tangle execute DIR [--grasp friction|weld]`: the same physics without rendering; writes
// DIR/execution.json and exits 1 when the verdict fails.
#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <string>

#include "apps/commands.hpp"
#include "planner/scenario.hpp"
#include "render/png_writer.hpp"
#include "render/quality.hpp"
#include "render/video.hpp"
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
  std::string quality = "default";
  int renderThreads = 0;
  double recordAheadMb = static_cast<double>(render::kDefaultRecordAheadBytes >> 20);
  // Knobs of the preset overridden (docs/rendering.md's sweep).
  std::optional<int> shadowSize, samples;
  std::optional<bool> reflection, smoothEdges;
  std::optional<int> frame;  // only this frame, to `out`
  std::string out;
};

// The preset with the knobs the command line overrides; its name says which.
render::RenderQuality chooseQuality(const RenderArgs& a) {
  render::RenderQuality q = render::renderQuality(a.quality, "--quality");
  auto note = [&q](const std::string& knob, const std::string& value) { q.name += "+" + knob + "=" + value; };
  if (a.shadowSize) {
    q.shadowSize = *a.shadowSize;
    note("shadow-size", std::to_string(q.shadowSize));
  }
  if (a.samples) {
    q.samples = *a.samples;
    note("samples", std::to_string(q.samples));
  }
  if (a.reflection) {
    q.reflection = *a.reflection;
    note("reflection", q.reflection ? "on" : "off");
  }
  if (a.smoothEdges) {
    q.smoothEdges = *a.smoothEdges;
    note("smooth-edges", q.smoothEdges ? "on" : "off");
  }
  return q;
}

// Films nothing but frame `index`, on the physics thread, with the renderer a whole render uses.
class OneFrameSink : public sim::FrameSink {
 public:
  OneFrameSink(int index, const render::RenderSinkOptions& options) : index_(index), o_(options) {}

  void frame(const sim::FrameInfo& info) override {
    frames_ = info.frameCount;
    if (info.frameIndex != index_) return;
    render::OffscreenRenderer renderer(info.m, o_.width, o_.height, o_.where, o_.quality);
    std::vector<std::string> overlay;
    if (o_.height >= render::kMinOverlayHeight) overlay = render::overlayLines(info);
    image_ = renderer.render(info.d, o_.camera, overlay);
  }

  int frames() const { return frames_; }
  const std::optional<render::Image>& image() const { return image_; }

 private:
  int index_;
  render::RenderSinkOptions o_;
  int frames_ = 0;
  std::optional<render::Image> image_;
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

// CPU seconds (user + system) of this process's threads, or of its waited-for children (ffmpeg).
double cpuSeconds(int who) {
  rusage u{};
  ::getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int runRender(const RenderArgs& a) {
  const auto size = parseSize(a.size);
  if (!size) throw InputError("--size", "", "expected WxH with 16..8192 each, got '" + a.size + "'");
  const render::RenderQuality quality = chooseQuality(a);
  if (a.frame && a.out.empty()) throw InputError("--frame", "", "needs --out PNG");
  if (!a.frame && !a.out.empty()) throw InputError("--out", "", "only with --frame K");
  if (a.frame) render::requirePngWritable(a.out);
  const Loaded l = loadRun(a.dir);

  render::RenderSinkOptions ro;
  ro.width = size->first;
  ro.height = size->second;
  ro.fps = a.fps;
  ro.quality = quality;
  ro.renderThreads = a.renderThreads;
  ro.recordAheadBytes = static_cast<size_t>(a.recordAheadMb * 1048576.0);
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
  if (a.frame) {
    sim::ExecOptions eo;
    eo.frameRate = a.fps;
    OneFrameSink one(*a.frame, ro);
    sim::execute(l.plan, l.scene, eo, &one);
    if (!one.image())
      throw InputError("--frame", "", "the run has " + std::to_string(one.frames()) + " frames (0.." +
                                          std::to_string(one.frames() - 1) + "), got " + std::to_string(*a.frame));
    render::writePng(a.out, *one.image());
    std::printf("wrote %s (frame %d of %d, %dx%d, quality %s)\n", a.out.c_str(), *a.frame, one.frames(), ro.width,
                ro.height, quality.name.c_str());
    return 0;
  }
  const fs::path frames = fs::path(a.dir) / "frames";
  clearFrames(frames);
  ro.framesDir = frames.string();
  ro.videoPath = (fs::path(a.dir) / "video.mp4").string();
  const double cpu0 = cpuSeconds(RUSAGE_SELF), childCpu0 = cpuSeconds(RUSAGE_CHILDREN);
  render::RenderSink sink(ro);

  sim::ExecOptions eo;
  eo.frameRate = a.fps;
  const double physicsCpu0 = render::threadCpuSeconds();
  const sim::ExecutionResult r = sim::execute(l.plan, l.scene, eo, &sink);
  const double physicsCpu = render::threadCpuSeconds() - physicsCpu0;
  const double cpu = cpuSeconds(RUSAGE_SELF) - cpu0, ffmpegCpu = cpuSeconds(RUSAGE_CHILDREN) - childCpu0;
  const std::string out = (fs::path(a.dir) / "execution.json").string();
  writeJson(out, r.toJson());
  printVerdict(r, out);
  // Rendering, PNG and video writing overlap the physics on other threads, so the throughput is
  // frames over the wall time of the whole filmed run (physics included). CPU per frame is what a
  // loaded machine changes least: this process (the physics thread, the render threads, the rest:
  // the video writer, GL helper threads, start-up) and ffmpeg.
  const int n = std::max(1, sink.frames());
  const double renderCpu = sink.renderCpuSeconds() + sink.pngCpuSeconds();
  const double fpsWall = sink.wallSeconds() > 0 ? sink.frames() / sink.wallSeconds() : 0.0;
  std::printf("%d frames %dx%d at %g fps, quality %s, %d render threads -> %s, %s/frame_*.png in %.1f s, "
              "%.1f frames/s; CPU per frame %.1f ms: physics thread %.1f, render threads %.1f (GL %.1f, PNG %.1f), "
              "other %.1f, ffmpeg %.1f; physics thread waited %.1f ms per frame\n",
              sink.frames(), ro.width, ro.height, a.fps, quality.name.c_str(), sink.renderThreads(),
              ro.videoPath.c_str(), ro.framesDir.c_str(), sink.wallSeconds(), fpsWall, 1e3 * (cpu + ffmpegCpu) / n,
              1e3 * physicsCpu / n, 1e3 * renderCpu / n, 1e3 * sink.renderCpuSeconds() / n,
              1e3 * sink.pngCpuSeconds() / n, 1e3 * (cpu - physicsCpu - renderCpu) / n, 1e3 * ffmpegCpu / n,
              1e3 * sink.waitSeconds() / n);
  // Per stage, CPU ms per frame of the thread that does it. The render threads' GL stages hold
  // all of llvmpipe's rasterization only with LP_NUM_THREADS=0 (set when there are several
  // render threads); with one, its rasterizer threads land in "other".
  const render::RenderStageTimes st = sink.stageTimes();
  const double ms = 1e3 / n;
  std::printf("stages, CPU ms per frame: mjv_updateScene %.2f, scene upload %.2f, mjr_render %.1f, overlay %.1f, "
              "readPixels %.1f, smoothing %.1f, PNG %.1f, encode (ffmpeg) %.1f\n",
              ms * sink.recordSeconds(), ms * st.upload, ms * st.draw, ms * st.overlay, ms * st.readPixels,
              ms * st.smoothing, ms * sink.pngCpuSeconds(), ms * ffmpegCpu);
  const render::RenderSink::Stalls stalls = sink.stalls();
  std::printf("stalls, wall ms per frame: physics blocked on the scene queue %.1f (peak %.0f MB), render threads "
              "idle %.1f, blocked on the writer %.1f (start-up %.1f s), writer waiting for the next frame %.1f, pipe to "
              "ffmpeg %.1f, ffmpeg close %.2f s; 2-core bound %.1f frames/s\n",
              ms * stalls.physicsBlocked, sink.peakRecordedBytes() / 1048576.0, ms * stalls.renderIdle,
              ms * stalls.renderBlocked, stalls.renderStartup, ms * stalls.writerIdle, ms * stalls.pipeWrite,
              stalls.close, cpu + ffmpegCpu > 0 ? 2.0 * n / (cpu + ffmpegCpu) : 0.0);
  nlohmann::json stats = {
      {"frames", sink.frames()},
      {"width", ro.width},
      {"height", ro.height},
      {"fps", a.fps},
      {"quality",
       {{"name", quality.name},
        {"shadow_size", quality.shadowSize},
        {"samples", quality.samples},
        {"smooth_edges", quality.smoothEdges},
        {"reflection", quality.reflection},
        {"slices", quality.slices},
        {"stacks", quality.stacks},
        {"box_quads", quality.boxQuads},
        {"x264_preset", quality.x264Preset}}},
      {"render_threads", sink.renderThreads()},
      {"lp_num_threads", std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : ""},
      {"wall_seconds", sink.wallSeconds()},
      {"frames_per_second", fpsWall},
      {"cpu_ms_per_frame",
       {{"total", ms * (cpu + ffmpegCpu)},
        {"process", ms * cpu},
        {"physics_thread", ms * physicsCpu},
        {"mjv_update_scene", ms * sink.recordSeconds()},
        {"scene_upload", ms * st.upload},
        {"mjr_render", ms * st.draw},
        {"overlay", ms * st.overlay},
        {"read_pixels", ms * st.readPixels},
        {"smoothing", ms * st.smoothing},
        {"png", ms * sink.pngCpuSeconds()},
        {"other_threads", ms * (cpu - physicsCpu - renderCpu)},
        {"ffmpeg", ms * ffmpegCpu}}},
      {"physics_wait_ms_per_frame", ms * sink.waitSeconds()},
      // Wall ms per frame each stage spends idle or blocked (docs/rendering.md, "Stalls").
      {"stalls_ms_per_frame",
       {{"physics_blocked_on_scene_queue", ms * stalls.physicsBlocked},
        {"render_threads_idle", ms * stalls.renderIdle},
        {"render_threads_blocked_on_writer", ms * stalls.renderBlocked},
        {"render_threads_startup", ms * stalls.renderStartup},
        {"writer_idle", ms * stalls.writerIdle},
        {"pipe_write", ms * stalls.pipeWrite},
        {"ffmpeg_close", ms * stalls.close}}},
      {"record_ahead", {{"frames", sink.recordAheadFrames()}, {"peak_mb", sink.peakRecordedBytes() / 1048576.0}}},
      {"two_core_bound_fps", cpu + ffmpegCpu > 0 ? 2.0 * n / (cpu + ffmpegCpu) : 0.0},
  };
  writeJson((fs::path(a.dir) / "render.json").string(), stats);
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
  render->add_option("--quality", a->quality, "draft (no shadows or anti-aliasing), default, high")
      ->capture_default_str();
  render->add_option("--render-threads", a->renderThreads,
                     "GL contexts rendering alternate frames (0: one per core, at most " +
                         std::to_string(render::kMaxRenderThreads) + ")")
      ->capture_default_str()
      ->check(CLI::Range(0, render::kMaxRenderThreads));
  render->add_option("--record-ahead-mb", a->recordAheadMb,
                     "recorded scenes the physics may run ahead of the renders (MB; 0: lockstep, one scene)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 4096.0));
  render->add_option("--shadow-size", a->shadowSize, "override the preset: shadow-map texels per side (0: no shadows)")
      ->check(CLI::Range(0, 8192));
  render->add_option("--samples", a->samples, "override the preset: multisamples per pixel (0: none)")
      ->check(CLI::Range(0, 16));
  render->add_option("--reflection", a->reflection, "override the preset: mirror image in reflective floors (on|off)");
  render->add_option("--smooth-edges", a->smoothEdges, "override the preset: CPU edge smoothing (on|off)");
  render->add_option("--frame", a->frame, "render only this frame (0-based) to --out")->check(CLI::NonNegativeNumber);
  render->add_option("--out", a->out, "PNG for --frame");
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
