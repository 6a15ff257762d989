#pragma once
// Video output: raw RGB frames piped to ffmpeg (H.264 MP4), and a FrameSink that renders an
// executor run (sim/executor.hpp) to DIR/frames/frame_NNNNN.png and a video.
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/renderer.hpp"
#include "exec/executor.hpp"

namespace tangle::render {

// Full path of `name` found on $PATH (executable), or "" if none.
std::string findExecutable(const std::string& name);

// Pipes frames to `ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v libx264
// -pix_fmt yuv420p -movflags +faststart OUT.mp4` (odd sizes are padded to even for yuv420p).
// ffmpeg's own messages go to OUT.mp4.log, which is removed when ffmpeg succeeds.
// Throws InputError("ffmpeg", "", ...) when ffmpeg is not installed.
// SIGPIPE is ignored while the writer is open (restored by close()), so a dying ffmpeg gives an
// error, not a killed process.
class VideoWriter {
 public:
  VideoWriter(std::string path, int width, int height, double fps);
  ~VideoWriter();  // closes without throwing if close() was not called
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // `img` must be width x height. Throws std::runtime_error if ffmpeg stopped reading.
  void write(const Image& img);
  // Waits for ffmpeg; throws std::runtime_error (with its last message) unless it exited 0.
  void close();

  int framesWritten() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  std::string failure(const std::string& what) const;

  std::string path_, log_;
  int width_, height_;
  FILE* pipe_ = nullptr;
  int frames_ = 0;
  struct SigpipeGuard;
  std::unique_ptr<SigpipeGuard> sigpipe_;
};

struct RenderSinkOptions {
  int width = 640, height = 480;
  double fps = 30;              // must equal the executor's ExecOptions::frameRate
  CameraSpec camera;            // empty name + no fields: the free default camera
  std::string framesDir;        // "" = no PNG frames
  std::string videoPath;        // "" = no video
  bool progress = true;         // progress on stderr (bar on a terminal, lines otherwise)
  std::string where = "model";  // names the model in errors
};

// Overlay text for one frame: problem, time, phase (and holder), grasp count.
std::vector<std::string> overlayLines(const sim::FrameInfo& info);

// Renders every frame it is given with one OffscreenRenderer (created on the first frame, on
// the calling thread) and writes the PNG and/or the video frame. The overlay is drawn on frames
// at least 240 px tall (the renderer's font is fixed; on smaller ones it would hide the scene).
//
// Threads: rendering stays on the calling thread (the GL rule, renderer.hpp). Writing a frame
// (PNG encoding, the pipe to ffmpeg) is done by one writer thread, in frame order, while the
// calling thread renders the next frames; at most a few frames (<= 64 MB) wait for it, then
// frame() blocks. An error of the writer (a PNG that cannot be written, ffmpeg gone) is thrown
// by the next frame() or by finish(), with its original type.
class RenderSink : public sim::FrameSink {
 public:
  explicit RenderSink(RenderSinkOptions options);
  ~RenderSink() override;  // stops the writer (dropping unwritten frames) if finish() was not called

  void frame(const sim::FrameInfo& info) override;
  void finish() override;  // writes the remaining frames, closes the video (throws if ffmpeg failed)

  int frames() const { return frames_; }
  // Seconds, summed over frames. renderSeconds: the calling thread in the renderer; png and
  // encode: the writer thread (they overlap rendering); waitSeconds: the calling thread blocked
  // on a full queue; wallSeconds: from the first frame to the end of finish() (physics included).
  double renderSeconds() const { return renderSeconds_; }
  double pngSeconds() const;     // (may be read while the writer runs)
  double encodeSeconds() const;
  double waitSeconds() const { return waitSeconds_; }
  double wallSeconds() const { return wallSeconds_; }

 private:
  struct Job {
    Image img;
    int index = 0;
  };
  void progress(const sim::FrameInfo& info, bool last);
  void writerLoop();
  void write(const Job& job);  // on the writer thread
  void stopWriter(bool drain);
  void rethrowWriterError();

  RenderSinkOptions o_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  const mjModel* model_ = nullptr;
  std::unique_ptr<VideoWriter> video_;
  int frames_ = 0;
  double renderSeconds_ = 0, pngSeconds_ = 0, encodeSeconds_ = 0, waitSeconds_ = 0, wallSeconds_ = 0;
  double firstFrame_ = -1;
  bool tty_ = false;
  int lastPercent_ = -1;
  double start_ = 0, lastDraw_ = -1;

  // The writer thread, its queue and pngSeconds_ / encodeSeconds_ (guarded by mutex_).
  std::thread writer_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;     // writer: a job or stop; frame(): room in the queue
  std::deque<Job> queue_;
  size_t maxQueued_ = 1;
  bool stop_ = false, drop_ = false;
  std::exception_ptr error_;
};

}  // namespace tangle::render
