#pragma once
// Video output: raw RGB frames piped to ffmpeg (H.264 MP4), and a FrameSink that renders an
// executor run (sim/executor.hpp) to DIR/frames/frame_NNNNN.png and a video.
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <functional>
#include <map>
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

// Pipes frames to `ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v libx264 -preset P
// -pix_fmt yuv420p -movflags +faststart OUT.mp4` (odd sizes are padded to even for yuv420p).
// `x264Preset` is libx264's speed/size trade-off (ultrafast ... medium ... veryslow) at its
// default quality (CRF 23).
// ffmpeg's own messages go to OUT.mp4.log, which is removed when ffmpeg succeeds.
// Throws InputError("ffmpeg", "", ...) when ffmpeg is not installed.
// SIGPIPE is ignored while the writer is open (restored by close()), so a dying ffmpeg gives an
// error, not a killed process.
class VideoWriter {
 public:
  VideoWriter(std::string path, int width, int height, double fps, const std::string& x264Preset = "medium");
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

// RenderSinkOptions::recordAheadBytes by default (docs/rendering.md, "Record ahead").
constexpr size_t kDefaultRecordAheadBytes = size_t{192} << 20;

struct RenderSinkOptions {
  int width = 640, height = 480;
  double fps = 30;              // must equal the executor's ExecOptions::frameRate
  CameraSpec camera;            // empty name + no fields: the free default camera
  RenderQuality quality = renderQuality("default");
  int renderThreads = 0;        // GL contexts rendering alternate frames; 0: defaultRenderThreads()
  std::string framesDir;        // "" = no PNG frames
  std::string videoPath;        // "" = no video
  bool progress = true;         // progress on stderr (bar on a terminal, lines otherwise)
  std::string where = "model";  // names the model in errors
  // Recorded scenes waiting for a render thread, at most this many bytes (at least one scene):
  // the physics thread runs ahead of the renders by up to this much, so a slow stretch of
  // physics (contacts, a replan) does not starve the render threads. A TakeOut frame's scene is
  // ~25 KB, so the default holds ~7000 frames (a CenterHook video whole); 0 keeps the physics in
  // lockstep with the renders (one scene waiting).
  size_t recordAheadBytes = kDefaultRecordAheadBytes;
  // Called on the render thread right after frame `frameIndex` is drawn (tests use it to make
  // frames finish out of order).
  std::function<void(int frameIndex)> afterRender;
};

// Render threads when RenderSinkOptions::renderThreads is 0: one per core, at most
// kMaxRenderThreads (docs/rendering.md: two contexts keep two cores busy where one keeps ~1.2).
constexpr int kMaxRenderThreads = 4;
int defaultRenderThreads();

// Frames below this height go without the overlay (the renderer's font is fixed, 150 % scale,
// ~25 px a line: four lines would cover the picture).
constexpr int kMinOverlayHeight = 240;

// Overlay text for one frame: problem, time, phase (and holder), grasp count.
std::vector<std::string> overlayLines(const sim::FrameInfo& info);

// Films an executor run: each frame it is given is recorded as a FrameScene on the calling
// (physics) thread, rendered by one of `renderThreads` render threads (each with its own GL
// context and OffscreenRenderer, sharing one read-only model copy), written as a PNG by that
// thread, and passed to the video in frame order. The overlay is drawn on frames at least
// 240 px tall (the renderer's font is fixed; on smaller ones it would hide the scene).
//
// Threads: the calling thread only steps the physics and records scenes (mjv_updateScene).
// Render threads take frames in turn; the pipe to ffmpeg is fed by one writer thread, strictly
// in frame order (frames finished early wait for the ones before them). At most a few frames
// (<= 64 MB of pixels, 2 per render thread + 2) are rendered or rendering and not yet in the
// video (then the render threads wait for the writer); recorded scenes queue up to
// recordAheadBytes (then frame() blocks). An error on any thread (a PNG that cannot be written, ffmpeg gone, a GL
// failure) is thrown by the next frame() or by finish(), with its original type.
class RenderSink : public sim::FrameSink {
 public:
  explicit RenderSink(RenderSinkOptions options);
  ~RenderSink() override;  // stops all threads (dropping unwritten frames) if finish() was not called

  void frame(const sim::FrameInfo& info) override;
  void finish() override;  // writes the remaining frames, closes the video (throws if ffmpeg failed)

  int frames() const { return frames_; }
  int renderThreads() const { return threads_; }
  // Seconds, summed over frames. CPU of the render threads: renderCpuSeconds in the renderer
  // (GL, overlay, read-back, edge smoothing; all of the GL work when llvmpipe rasterizes on the
  // calling thread), pngCpuSeconds writing PNGs. Wall clock: encodeSeconds, the writer thread's
  // pipe to ffmpeg; recordSeconds (CPU), the calling thread recording scenes (mjv_updateScene and
  // the copy into a FrameScene); stageTimes, the renderers' stages; waitSeconds, the calling
  // thread blocked on a full pipeline; wallSeconds, from the first frame to the end of finish()
  // (physics included).
  double renderCpuSeconds() const;  // (may be read while the threads run)
  RenderStageTimes stageTimes() const;
  double pngCpuSeconds() const;
  double encodeSeconds() const;
  double recordSeconds() const { return recordSeconds_; }
  double waitSeconds() const { return waitSeconds_; }
  double wallSeconds() const { return wallSeconds_; }

  // Where the pipeline stalls, wall seconds summed over frames (docs/rendering.md, "Stalls"):
  // render threads idle for want of a recorded scene (summed over the threads, start-up wait for
  // the other contexts apart), the writer idle for want of the next frame in order, and the
  // writer blocked in the pipe to ffmpeg (x264 slower than the frames come). waitSeconds() is
  // the physics thread blocked on the in-flight cap.
  struct Stalls {
    double physicsBlocked = 0;  // = waitSeconds()
    double renderIdle = 0;      // render threads waiting for a scene (sum over threads)
    double renderBlocked = 0;   // render threads waiting for the writer (the image window full)
    double renderStartup = 0;   // render threads making their contexts and waiting for the others
    double writerIdle = 0;      // writer waiting for the next in-order frame
    double pipeWrite = 0;       // writer blocked writing a frame to ffmpeg
    double close = 0;           // finish(): ffmpeg flushing its last frames
  };
  Stalls stalls() const;
  // Most bytes of recorded scenes queued at once, and how many scenes the queue holds.
  size_t peakRecordedBytes() const;
  size_t recordAheadFrames() const;

 private:
  struct Job {
    long seq = 0;  // order of arrival: the video's order
    int index = 0;  // the executor's frame index: the PNG's name
    FrameScene scene;
    std::vector<std::string> overlay;
    double time = 0;     // simulated time (progress)
    int frameCount = 0;  // frames of the whole run (progress)
    size_t bytes() const;  // memory the queued job holds
  };
  struct Rendered {
    Image image;
    double time = 0;
    int frameCount = 0;
  };
  void start(const sim::FrameInfo& info);  // first frame: model copy, render and writer threads
  // Frames done (in the video, or rendered without one) of `total`; mutex_ held. Shows what is
  // finished, not what is recorded: the physics runs ahead of the renders.
  void progress(long done, int total, double simTime);
  void renderLoop(int thread);
  void writerLoop();
  void fail(std::exception_ptr e);  // first error wins; wakes everybody
  void stopThreads(bool drain);
  void rethrowError();

  RenderSinkOptions o_;
  int threads_ = 1;
  const mjModel* model_ = nullptr;
  std::unique_ptr<SceneRecorder> recorder_;
  sim::ModelPtr renderModel_;         // copy with the quality's sizes (nullptr: model_ fits)
  std::unique_ptr<VideoWriter> video_;
  int frames_ = 0;
  double recordSeconds_ = 0, waitSeconds_ = 0, wallSeconds_ = 0;
  double firstFrame_ = -1;
  bool tty_ = false;
  int lastPercent_ = -1;
  double start_ = 0, lastDraw_ = -1;

  // Shared by all threads, guarded by mutex_.
  mutable std::mutex mutex_;
  std::condition_variable wake_;      // any change: a job, a finished frame, room, stop, error
  std::deque<Job> todo_;              // recorded, not yet rendered
  std::map<long, Rendered> rendered_; // rendered, waiting for the video (by seq)
  long nextSeq_ = 0;                  // next seq frame() gives out
  long nextWrite_ = 0;                // next seq the writer passes on
  long maxInFlight_ = 2;              // images: a render thread takes seq only if seq - nextWrite_ < this
  size_t maxRecorded_ = 1;            // scenes in todo_ (from recordAheadBytes and the first scene's size)
  size_t recordedBytes_ = 0, peakRecordedBytes_ = 0;  // todo_'s scenes (now, most)
  int ready_ = 0;                     // render threads with their GL context made
  bool stop_ = false, drop_ = false;
  std::exception_ptr error_;
  double renderCpuSeconds_ = 0, pngCpuSeconds_ = 0, encodeSeconds_ = 0;
  Stalls stalls_;
  RenderStageTimes stages_;
  std::vector<std::thread> renderers_;
  std::thread writer_;
};

}  // namespace tangle::render
