#pragma once
// Off-screen rendering of a MuJoCo scene to an RGB image.
//
// THREADING: single-threaded. An OffscreenRenderer owns an OpenGL context (OSMesa today), which
// must be created, used and destroyed on one thread. Render from one thread only; planning
// threads must hand states to that thread rather than render themselves.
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

#include "sim/world.hpp"

namespace tangle::render {

class GlContext;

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

class OffscreenRenderer {
 public:
  // `m` must outlive the renderer and keep its sizes (mjData passed to render() is for `m`).
  // If m->vis.global.offwidth/offheight are smaller than width/height, the renderer works on a
  // private copy of the model with them enlarged; the caller's model is never modified.
  // `where` names the model in error messages (e.g. its file path).
  OffscreenRenderer(const mjModel* m, int width, int height, std::string where = "model");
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

  // Decoration geoms (mjv_initGeom'd: markers, lines) drawn with the model in every later
  // render(); the scene is enlarged if they do not fit. An empty list removes them.
  void setExtraGeoms(std::vector<mjvGeom> geoms) { extraGeoms_ = std::move(geoms); }

 private:
  const mjModel* m_;            // the model rendered (caller's or ownModel_)
  sim::ModelPtr ownModel_;      // private copy when the offscreen buffer had to be enlarged
  int width_, height_;
  std::string where_;
  std::unique_ptr<GlContext> gl_;
  mjvScene scene_;
  mjrContext con_;
  mjvOption opt_;
  std::vector<unsigned char> scratch_;  // bottom-up pixels from mjr_readPixels
  std::vector<mjvGeom> extraGeoms_;
};

}  // namespace tangle::render
