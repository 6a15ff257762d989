#pragma once
// Off-screen rendering of a MuJoCo scene to an RGB image.
//
// THREADING: an OffscreenRenderer owns an OpenGL context (OSMesa today), which must be created,
// used and destroyed on one thread. Several renderers, each on its own thread, may render at
// once (one GL context each). Other threads hand them states as a FrameScene: SceneRecorder
// turns an mjData into one on the thread that owns the mjData (video.hpp's RenderSink does this).
//
// Reuse: construct once, call render() for many frames (video). All GL objects (context,
// mjrContext buffers, fonts, mesh/texture uploads) and the mjvScene are allocated once in the
// constructor; render() allocates no GL objects.
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/quality.hpp"
#include "sim/world.hpp"

namespace tangle::render {

class GlContext;

// CPU seconds the calling thread has used (CLOCK_THREAD_CPUTIME_ID).
double threadCpuSeconds();

// CPU seconds of the calling thread in each stage of OffscreenRenderer::render, summed over
// frames. When llvmpipe rasterizes on the drawing thread (LP_NUM_THREADS=0, which several
// render threads ask for) `draw` holds all of the GL work; otherwise its rasterizer threads'
// share is not in it.
struct RenderStageTimes {
  double upload = 0;      // the recorded scene copied into the renderer's mjvScene
  double draw = 0;        // mjr_render, then glFinish
  double overlay = 0;     // mjr_overlay (text), then glFinish
  double readPixels = 0;  // mjr_readPixels (MSAA resolve + read back) and the row flip
  double smoothing = 0;   // smoothEdges on the CPU (quality.smoothEdges)
  int frames = 0;

  double total() const { return upload + draw + overlay + readPixels + smoothing; }
  RenderStageTimes& operator+=(const RenderStageTimes& o);
};

// 8-bit RGB image, rows top-to-bottom, row stride 3 * width.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

// Which camera to render from.
//  - cameraName non-empty: that camera of the model (unknown name -> InputError).
//  - otherwise a free camera; every unset field takes the default that frames the whole model
//    (lookat = m->stat.center, distance = 1.5 * m->stat.extent, azimuth/elevation from
//    m->vis.global), i.e. mjv_defaultFreeCamera.
struct CameraSpec {
  std::string cameraName;
  std::optional<std::array<double, 3>> lookat;
  std::optional<double> distance;   // metres
  std::optional<double> azimuth;    // degrees
  std::optional<double> elevation;  // degrees

  static CameraSpec named(std::string name) {
    CameraSpec c;
    c.cameraName = std::move(name);
    return c;
  }
};

// One frame's abstract scene (what mjv_updateScene makes of an mjData), detached from the mjData:
// recorded on the thread that steps the physics, drawn later by a renderer on its GL thread.
struct FrameScene {
  std::vector<mjvGeom> geoms;
  int nlight = 0;
  std::array<mjvLight, mjMAXLIGHT> lights{};
  std::array<mjvGLCamera, 2> camera{};
  std::vector<float> skinvert, skinnormal;  // skinned meshes' vertices (models with skins)
};

// Records FrameScenes of one model: an mjvScene and the visibility options, no GL. Use it on the
// thread that owns the mjData (mjv_updateScene reads the model and the data).
class SceneRecorder {
 public:
  // `m` must outlive the recorder; `where` names the model in error messages.
  explicit SceneRecorder(const mjModel* m, std::string where = "model");
  ~SceneRecorder();
  SceneRecorder(const SceneRecorder&) = delete;
  SceneRecorder& operator=(const SceneRecorder&) = delete;

  // Geom groups as OffscreenRenderer::setGeomGroupVisible.
  void setGeomGroupVisible(int group, bool visible);
  bool geomGroupVisible(int group) const;

  // The scene of the state in `d` (after mj_forward / mj_kinematics) seen from `camera`.
  // Throws InputError(where, "camera '<name>'", "not found ...") for an unknown camera.
  void record(const mjData* d, const CameraSpec& camera, FrameScene& out);

  const mjModel* model() const { return m_; }

 private:
  const mjModel* m_;
  std::string where_;
  mjvScene scene_;
  mjvOption opt_;
};

class OffscreenRenderer {
 public:
  // `m` must outlive the renderer and keep its sizes (mjData passed to render() is for `m`).
  // If m->vis.global.offwidth/offheight are smaller than width/height, or `quality` asks for
  // another shadow-map size or sample count than the model's, the renderer works on a private
  // copy of the model (renderModel()); the caller's model is never modified. Without `quality`
  // the model's own settings are used. `where` names the model in error messages.
  OffscreenRenderer(const mjModel* m, int width, int height, std::string where = "model",
                    std::optional<RenderQuality> quality = std::nullopt);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Geom group visibility (0 <= group < mjNGROUP). Default: groups 0,1,2 shown (visual),
  // 3..5 hidden (group 3 = the robot's collision geoms).
  void setGeomGroupVisible(int group, bool visible);
  bool geomGroupVisible(int group) const;

  // Renders the state in `d` (after mj_forward / mj_kinematics) and returns the image.
  // Non-empty overlayLines are drawn as text in the top-left corner, one line each.
  // Throws InputError(where, "camera '<name>'", "not found ...") for an unknown camera.
  Image render(const mjData* d, const CameraSpec& camera,
               const std::vector<std::string>& overlayLines = {});

  // Renders a recorded scene of this renderer's model (or of a copy of it, renderModel()).
  Image render(const FrameScene& scene, const std::vector<std::string>& overlayLines = {});

  // Stage times of the last render() and of all of them.
  const RenderStageTimes& lastTimes() const { return last_; }
  const RenderStageTimes& totalTimes() const { return total_; }

  // The model whose sizes and quality a renderer of `width` x `height` at `quality` needs: `m`
  // itself (nullptr returned) when it already fits, else a copy with offwidth/offheight and
  // vis.quality set. Renderers on several threads can share one such copy (read-only).
  static sim::ModelPtr renderModel(const mjModel* m, int width, int height,
                                   const std::optional<RenderQuality>& quality);

  // Decoration geoms (mjv_initGeom'd: markers, lines) drawn with the model in every later
  // render(); the scene is enlarged if they do not fit. An empty list removes them.
  void setExtraGeoms(std::vector<mjvGeom> geoms) { extraGeoms_ = std::move(geoms); }

 private:
  Image draw(const std::vector<std::string>& overlayLines);  // scene_ filled: GL work, pixels

  const mjModel* m_;            // the model rendered (caller's or ownModel_)
  sim::ModelPtr ownModel_;      // private copy with the offscreen buffer and quality it needs
  int width_, height_;
  std::string where_;
  std::optional<RenderQuality> quality_;
  SceneRecorder recorder_;      // for render(mjData): the caller's model
  FrameScene frame_;            // scratch of render(mjData)
  std::unique_ptr<GlContext> gl_;
  mjvScene scene_;
  mjrContext con_;
  std::vector<unsigned char> scratch_;  // bottom-up pixels from mjr_readPixels
  RenderStageTimes last_, total_;
  std::vector<mjvGeom> extraGeoms_;  // decorations drawn after every frame's geoms
};

}  // namespace tangle::render
