#include "render/video.hpp"

#include <signal.h>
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

#include "render/png_writer.hpp"
#include "sim/error.hpp"

namespace tangle::render {
namespace {

constexpr int kMinOverlayHeight = 240;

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

VideoWriter::VideoWriter(std::string path, int width, int height, double fps)
    : path_(std::move(path)), log_(path_ + ".log"), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw InputError(path_, "size", "must be positive");
  if (!(fps > 0) || !std::isfinite(fps)) throw InputError(path_, "fps", "must be a positive number");
  const std::string ffmpeg = findExecutable("ffmpeg");
  if (ffmpeg.empty())
    throw InputError("ffmpeg", "", "not found on PATH: install the Debian package 'ffmpeg' to write videos");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string cmd = shellQuote(ffmpeg) + " -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                          std::to_string(width) + "x" + std::to_string(height) + " -r " + rate +
                          " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p"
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

RenderSink::RenderSink(RenderSinkOptions options) : o_(std::move(options)) {
  tty_ = ::isatty(STDERR_FILENO) == 1;
  if (!o_.framesDir.empty()) std::filesystem::create_directories(o_.framesDir);
  if (!o_.videoPath.empty()) video_ = std::make_unique<VideoWriter>(o_.videoPath, o_.width, o_.height, o_.fps);
  // Frames waiting for the writer: enough to ride out a slow PNG, at most 64 MB of pixels.
  constexpr size_t kMaxQueuedBytes = size_t{64} << 20;
  const size_t frameBytes = static_cast<size_t>(o_.width) * static_cast<size_t>(o_.height) * 3;
  maxQueued_ = std::clamp<size_t>(kMaxQueuedBytes / std::max<size_t>(frameBytes, 1), 1, 4);
  if (!o_.framesDir.empty() || video_) writer_ = std::thread([this] { writerLoop(); });
  start_ = now();
}

RenderSink::~RenderSink() { stopWriter(/*drain=*/false); }

void RenderSink::stopWriter(bool drain) {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    if (!drain) drop_ = true;
  }
  wake_.notify_all();
  writer_.join();
}

void RenderSink::rethrowWriterError() {
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    e = error_;
  }
  if (e) std::rethrow_exception(e);
}

void RenderSink::writerLoop() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return !queue_.empty() || stop_; });
      if (drop_ || error_ || queue_.empty()) return;  // stop_ with nothing left (or an abort)
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    wake_.notify_all();  // room in the queue
    try {
      write(job);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
      wake_.notify_all();
      return;
    }
  }
}

void RenderSink::write(const Job& job) {
  double t0 = now(), png = 0, encode = 0;
  if (!o_.framesDir.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", job.index);
    writePng((std::filesystem::path(o_.framesDir) / name).string(), job.img);
    const double t1 = now();
    png = t1 - t0;
    t0 = t1;
  }
  if (video_) {
    video_->write(job.img);
    encode = now() - t0;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pngSeconds_ += png;
  encodeSeconds_ += encode;
}

double RenderSink::pngSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pngSeconds_;
}

double RenderSink::encodeSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return encodeSeconds_;
}

void RenderSink::frame(const sim::FrameInfo& info) {
  rethrowWriterError();
  if (!renderer_) {
    model_ = info.m;
    renderer_ = std::make_unique<OffscreenRenderer>(info.m, o_.width, o_.height, o_.where);
  } else if (info.m != model_) {
    throw std::logic_error("RenderSink: frames of two different models");
  }
  const double t0 = now();
  if (firstFrame_ < 0) firstFrame_ = t0;
  // The renderer's overlay font is fixed (150 % scale, ~25 px a line): below 240 px of height
  // four lines would cover the picture, so small previews go without.
  Image img = renderer_->render(info.d, o_.camera,
                                o_.height >= kMinOverlayHeight ? overlayLines(info) : std::vector<std::string>{});
  const double t1 = now();
  renderSeconds_ += t1 - t0;
  if (writer_.joinable()) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return queue_.size() < maxQueued_ || error_; });
      if (!error_) queue_.push_back(Job{std::move(img), info.frameIndex});
    }
    wake_.notify_all();
    waitSeconds_ += now() - t1;
    rethrowWriterError();
  }
  ++frames_;
  if (o_.progress) progress(info, false);
}

void RenderSink::progress(const sim::FrameInfo& info, bool last) {
  const double elapsed = now() - start_;
  const double fps = elapsed > 0 ? frames_ / elapsed : 0.0;
  const int total = std::max(info.frameCount, 1);
  const int percent = std::min(100, frames_ * 100 / total);
  if (tty_) {
    if (!last && elapsed - lastDraw_ < 0.1 && frames_ < total) return;
    lastDraw_ = elapsed;
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::fprintf(stderr, "\rrender [%s%s] %3d%%  %d/%d frames  t = %.1f s  %.1f frames/s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), percent, frames_, total, info.time, fps);
    if (last) std::fputc('\n', stderr);
    std::fflush(stderr);
  } else if (last || percent / 10 != lastPercent_ / 10) {
    lastPercent_ = percent;
    std::fprintf(stderr, "render: %d/%d frames (%d%%), t = %.1f s, %.1f frames/s\n", frames_, total, percent,
                 info.time, fps);
  }
}

void RenderSink::finish() {
  stopWriter(/*drain=*/true);  // every queued frame written (or the writer's error kept)
  rethrowWriterError();
  if (video_) {
    const double t0 = now();
    video_->close();
    std::lock_guard<std::mutex> lock(mutex_);
    encodeSeconds_ += now() - t0;
  }
  if (firstFrame_ >= 0) wallSeconds_ = now() - firstFrame_;
  if (o_.progress && tty_ && frames_ > 0) std::fputc('\n', stderr);
}

}  // namespace tangle::render
