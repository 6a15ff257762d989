#include "render/video.hpp"

#include <signal.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "render/gl_context.hpp"
#include "render/png_writer.hpp"
#include "sim/error.hpp"

namespace tangle::render {
namespace {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

namespace {

std::string lastLines(const std::string& path, int n) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);)
    if (!l.empty()) lines.push_back(l);
  std::string out;
  for (size_t i = lines.size() > static_cast<size_t>(n) ? lines.size() - static_cast<size_t>(n) : 0;
       i < lines.size(); ++i)
    out += (out.empty() ? "" : " | ") + lines[i];
  return out;
}

}  // namespace

std::string findExecutable(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');) {
    const std::string full = (std::filesystem::path(dir.empty() ? "." : dir) / name).string();
    if (::access(full.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(full)) return full;
  }
  return "";
}

struct VideoWriter::SigpipeGuard {
  struct sigaction old {};
  SigpipeGuard() {
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, &old);
  }
  ~SigpipeGuard() { sigaction(SIGPIPE, &old, nullptr); }
};

VideoWriter::VideoWriter(std::string path, int width, int height, double fps, const std::string& x264Preset)
    : path_(std::move(path)), log_(path_ + ".log"), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw InputError(path_, "size", "must be positive");
  if (!(fps > 0) || !std::isfinite(fps)) throw InputError(path_, "fps", "must be a positive number");
  if (x264Preset.empty() || x264Preset.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos)
    throw InputError(path_, "x264 preset", "'" + x264Preset + "' is not a libx264 preset name");
  const std::string ffmpeg = findExecutable("ffmpeg");
  if (ffmpeg.empty())
    throw InputError("ffmpeg", "", "not found on PATH: install the Debian package 'ffmpeg' to write videos");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string cmd = shellQuote(ffmpeg) + " -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                          std::to_string(width) + "x" + std::to_string(height) + " -r " + rate +
                          " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset " + x264Preset + " -pix_fmt yuv420p"
                          " -movflags +faststart " +
                          shellQuote(path_) + " 2> " + shellQuote(log_);
  sigpipe_ = std::make_unique<SigpipeGuard>();
  pipe_ = ::popen(cmd.c_str(), "w");
  if (!pipe_) {
    sigpipe_.reset();
    throw std::runtime_error("video " + path_ + ": cannot start ffmpeg");
  }
}

VideoWriter::~VideoWriter() {
  if (pipe_) ::pclose(pipe_);
}

std::string VideoWriter::failure(const std::string& what) const {
  const std::string msg = lastLines(log_, 3);
  return "video " + path_ + ": " + what + (msg.empty() ? "" : ": " + msg) + " (log: " + log_ + ")";
}

void VideoWriter::write(const Image& img) {
  if (!pipe_) throw std::runtime_error("video " + path_ + ": write after close");
  if (img.width != width_ || img.height != height_ ||
      img.rgb.size() != static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3)
    throw std::invalid_argument("video " + path_ + ": frame is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", expected " + std::to_string(width_) + "x" +
                                std::to_string(height_));
  if (std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe_) != img.rgb.size()) {
    ::pclose(pipe_);
    pipe_ = nullptr;
    sigpipe_.reset();
    throw std::runtime_error(failure("ffmpeg stopped reading frames"));
  }
  ++frames_;
}

void VideoWriter::close() {
  if (!pipe_) return;
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  sigpipe_.reset();
  if (status == -1) throw std::runtime_error("video " + path_ + ": cannot wait for ffmpeg");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(failure(WIFEXITED(status) ? "ffmpeg exited with status " +
                                                             std::to_string(WEXITSTATUS(status))
                                                       : std::string("ffmpeg was killed")));
  std::error_code ec;
  std::filesystem::remove(log_, ec);
}

std::vector<std::string> overlayLines(const sim::FrameInfo& info) {
  // A free gripper approaching or closing, or a holder opening, while the other gripper holds
  // the ring is a hand-off; the plan's samples name only the step.
  const bool held = info.holder != sim::Holder::None;
  std::string phase = info.phase;
  if (phase == "handoff")
    phase = "hand-off";
  else if (held && (phase == "approach" || phase == "grasp" || phase == "release"))
    phase = "hand-off: " + phase;
  if (info.holder != sim::Holder::None) phase += " (held: " + sim::holderName(info.holder) + ")";
  char t[64];
  std::snprintf(t, sizeof t, "t = %.2f s", info.time);
  return {info.problem.empty() ? std::string("(no problem name)") : info.problem, t, "phase: " + phase,
          "grasps: " + std::to_string(info.graspCount)};
}

int defaultRenderThreads() {
  const unsigned cores = std::thread::hardware_concurrency();
  return std::clamp(static_cast<int>(cores), 1, kMaxRenderThreads);
}

size_t RenderSink::Job::bytes() const {
  size_t n = sizeof(Job) + scene.geoms.capacity() * sizeof(mjvGeom) +
             (scene.skinvert.capacity() + scene.skinnormal.capacity()) * sizeof(float);
  for (const std::string& line : overlay) n += line.capacity();
  return n;
}

RenderSink::RenderSink(RenderSinkOptions options) : o_(std::move(options)) {
  if (o_.renderThreads < 0 || o_.renderThreads > kMaxRenderThreads)
    throw InputError("render threads", "", "must be 0 (one per core) to " + std::to_string(kMaxRenderThreads) +
                                               ", got " + std::to_string(o_.renderThreads));
  threads_ = o_.renderThreads > 0 ? o_.renderThreads : defaultRenderThreads();
  tty_ = ::isatty(STDERR_FILENO) == 1;
  if (!o_.framesDir.empty()) std::filesystem::create_directories(o_.framesDir);
  if (!o_.videoPath.empty())
    video_ = std::make_unique<VideoWriter>(o_.videoPath, o_.width, o_.height, o_.fps, o_.quality.x264Preset);
  // Images rendering or rendered and not yet in the video: two per render thread (one rendering,
  // one waiting) and two for the writer, at most 64 MB of pixels (but at least one per render
  // thread and one more).
  constexpr size_t kMaxPipelineBytes = size_t{64} << 20;
  const size_t frameBytes = static_cast<size_t>(o_.width) * static_cast<size_t>(o_.height) * 3;
  const long byBytes = static_cast<long>(kMaxPipelineBytes / std::max<size_t>(frameBytes, 1));
  maxInFlight_ = std::clamp<long>(byBytes, threads_ + 1, 2L * threads_ + 2);
  start_ = now();
}

RenderSink::~RenderSink() { stopThreads(/*drain=*/false); }

void RenderSink::start(const sim::FrameInfo& info) {
  // Several contexts render side by side: each rasterizes on its own thread (before any
  // context exists; a user's LP_NUM_THREADS wins). docs/rendering.md: "Threads".
  if (threads_ > 1) preferRasterizingOnCallingThread();
  model_ = info.m;
  recorder_ = std::make_unique<SceneRecorder>(info.m, o_.where);
  // The render threads read only this copy, never the model the physics thread changes (welds,
  // a moved card): those changes reach the picture through the recorded scene.
  renderModel_ = OffscreenRenderer::renderModel(info.m, o_.width, o_.height, o_.quality);
  if (!renderModel_) {
    renderModel_.reset(mj_copyModel(nullptr, info.m));
    if (!renderModel_) throw MujocoError("mj_copyModel failed");
  }
  for (int k = 0; k < threads_; ++k) renderers_.emplace_back([this, k] { renderLoop(k); });
  if (video_) writer_ = std::thread([this] { writerLoop(); });
}

void RenderSink::fail(std::exception_ptr e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = e;
    todo_.clear();
    recordedBytes_ = 0;
    rendered_.clear();
  }
  wake_.notify_all();
}

void RenderSink::stopThreads(bool drain) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    if (!drain) drop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : renderers_)
    if (t.joinable()) t.join();
  renderers_.clear();
  if (writer_.joinable()) writer_.join();
}

void RenderSink::rethrowError() {
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    e = error_;
  }
  if (e) std::rethrow_exception(e);
}

void RenderSink::renderLoop(int /*thread*/) {
  try {
    const double s0 = now();
    OffscreenRenderer renderer(renderModel_.get(), o_.width, o_.height, o_.where, o_.quality);
    {
      // No thread renders until every context is made (mjr_makeContext reloads MuJoCo's
      // process-wide GL function table).
      std::unique_lock<std::mutex> lock(mutex_);
      ++ready_;
      wake_.notify_all();
      wake_.wait(lock, [this] { return ready_ == threads_ || error_ || drop_; });
      stalls_.renderStartup += now() - s0;
    }
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const double w0 = now();
        wake_.wait(lock, [this] { return !todo_.empty() || stop_ || error_; });
        stalls_.renderIdle += now() - w0;
        if (error_ || drop_ || todo_.empty()) return;  // an error, an abort, or nothing left
        // The next frame in order is always inside the window (it is rendered, rendering, or
        // the front of todo_), so this wait ends.
        const double w1 = now();
        wake_.wait(lock, [this] {
          return todo_.empty() || todo_.front().seq - nextWrite_ < maxInFlight_ || error_ || drop_;
        });
        stalls_.renderBlocked += now() - w1;
        if (error_ || drop_) return;
        if (todo_.empty()) continue;  // another thread took it
        job = std::move(todo_.front());
        todo_.pop_front();
        recordedBytes_ -= job.bytes();
      }
      const double t0 = threadCpuSeconds();
      Image img = renderer.render(job.scene, job.overlay);
      const double t1 = threadCpuSeconds();
      if (o_.afterRender) o_.afterRender(job.index);
      if (!o_.framesDir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", job.index);
        writePng((std::filesystem::path(o_.framesDir) / name).string(), img);
      }
      const double t2 = threadCpuSeconds();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        renderCpuSeconds_ += t1 - t0;
        stages_ += renderer.lastTimes();
        pngCpuSeconds_ += t2 - t1;
        if (video_) {
          rendered_.emplace(job.seq, Rendered{std::move(img), job.time, job.frameCount});
        } else {
          ++nextWrite_;  // nothing to keep in order: the frame is done
          if (o_.progress) progress(nextWrite_, job.frameCount, job.time);
        }
      }
      wake_.notify_all();
    }
  } catch (...) {
    fail(std::current_exception());
  }
}

void RenderSink::writerLoop() {
  try {
    for (;;) {
      Rendered frame;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const double w0 = now();
        wake_.wait(lock, [this] {
          return rendered_.count(nextWrite_) || error_ || drop_ || (stop_ && nextWrite_ == nextSeq_);
        });
        stalls_.writerIdle += now() - w0;
        if (error_ || drop_ || !rendered_.count(nextWrite_)) return;  // an error, an abort, or all written
        auto it = rendered_.find(nextWrite_);
        frame = std::move(it->second);
        rendered_.erase(it);
      }
      const double t0 = now();
      video_->write(frame.image);
      const double t1 = now();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        encodeSeconds_ += t1 - t0;
        stalls_.pipeWrite += t1 - t0;
        ++nextWrite_;
        if (o_.progress) progress(nextWrite_, frame.frameCount, frame.time);
      }
      wake_.notify_all();
    }
  } catch (...) {
    fail(std::current_exception());
  }
}

double RenderSink::renderCpuSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return renderCpuSeconds_;
}

RenderStageTimes RenderSink::stageTimes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stages_;
}

double RenderSink::pngCpuSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pngCpuSeconds_;
}

RenderSink::Stalls RenderSink::stalls() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stalls s = stalls_;
  s.physicsBlocked = waitSeconds_;
  return s;
}

size_t RenderSink::peakRecordedBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return peakRecordedBytes_;
}

size_t RenderSink::recordAheadFrames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return maxRecorded_;
}

double RenderSink::encodeSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return encodeSeconds_;
}

void RenderSink::frame(const sim::FrameInfo& info) {
  rethrowError();
  if (!recorder_) {
    start(info);
  } else if (info.m != model_) {
    throw std::logic_error("RenderSink: frames of two different models");
  }
  if (firstFrame_ < 0) firstFrame_ = now();
  const double c0 = threadCpuSeconds();
  Job job;
  job.index = info.frameIndex;
  recorder_->record(info.d, o_.camera, job.scene);
  // The renderer's overlay font is fixed (150 % scale, ~25 px a line): below 240 px of height
  // four lines would cover the picture, so small previews go without.
  if (o_.height >= kMinOverlayHeight) job.overlay = overlayLines(info);
  job.time = info.time;
  job.frameCount = info.frameCount;
  recordSeconds_ += threadCpuSeconds() - c0;
  const double t1 = now();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (nextSeq_ == 0)  // the first scene sizes the queue (later ones differ by a few geoms)
      maxRecorded_ = std::max<size_t>(1, o_.recordAheadBytes / std::max<size_t>(job.bytes(), 1));
    wake_.wait(lock, [this] { return todo_.size() < maxRecorded_ || error_; });
    if (!error_) {
      job.seq = nextSeq_++;
      recordedBytes_ += job.bytes();
      peakRecordedBytes_ = std::max(peakRecordedBytes_, recordedBytes_);
      todo_.push_back(std::move(job));
    }
  }
  wake_.notify_all();
  waitSeconds_ += now() - t1;
  rethrowError();
  ++frames_;
}

void RenderSink::progress(long done, int frameCount, double simTime) {
  const double elapsed = now() - start_;
  const double fps = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const int total = std::max(frameCount, 1);
  const int count = static_cast<int>(done);
  const int percent = std::min(100, count * 100 / total);
  if (tty_) {
    if (elapsed - lastDraw_ < 0.1 && count < total) return;
    lastDraw_ = elapsed;
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::fprintf(stderr, "\rrender [%s%s] %3d%%  %d/%d frames  t = %.1f s  %.1f frames/s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), percent, count, total, simTime, fps);
    std::fflush(stderr);
  } else if (percent / 10 != lastPercent_ / 10) {
    lastPercent_ = percent;
    std::fprintf(stderr, "render: %d/%d frames (%d%%), t = %.1f s, %.1f frames/s\n", count, total, percent, simTime,
                 fps);
  }
}

void RenderSink::finish() {
  stopThreads(/*drain=*/true);  // every recorded frame rendered and written (or the error kept)
  rethrowError();
  if (video_) {
    const double t0 = now();
    video_->close();
    std::lock_guard<std::mutex> lock(mutex_);
    encodeSeconds_ += now() - t0;
    stalls_.close += now() - t0;
  }
  if (firstFrame_ >= 0) wallSeconds_ = now() - firstFrame_;
  if (o_.progress && tty_ && frames_ > 0) std::fputc('\n', stderr);
}

}  // namespace tangle::render
