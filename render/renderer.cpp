#include "render/renderer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "render/gl_context.hpp"
#include "sim/error.hpp"

namespace tangle::render {
namespace {

constexpr int kMaxGeom = 10000;  // big scenes: PR2 + ring capsules + card boxes, with room

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int width, int height, std::string where)
    : m_(m), width_(width), height_(height), where_(std::move(where)) {
  if (!m) throw std::invalid_argument("OffscreenRenderer: null model");
  if (width <= 0 || height <= 0)
    throw InputError(where_, "size",
                     "must be positive, got " + std::to_string(width) + "x" +
                         std::to_string(height));
  sim::installMujocoHandlers();

  // The offscreen framebuffer MuJoCo allocates at mjr_makeContext is sized from the model.
  if (m->vis.global.offwidth < width || m->vis.global.offheight < height) {
    ownModel_.reset(mj_copyModel(nullptr, m));
    if (!ownModel_) throw MujocoError("mj_copyModel failed");
    ownModel_->vis.global.offwidth = std::max(ownModel_->vis.global.offwidth, width);
    ownModel_->vis.global.offheight = std::max(ownModel_->vis.global.offheight, height);
    m_ = ownModel_.get();
  }

  // The GL context must be current before mjr_makeContext (which resolves GL functions).
  gl_ = makeOffscreenGlContext(width, height);

  mjv_defaultScene(&scene_);
  mjr_defaultContext(&con_);
  mjv_defaultOption(&opt_);
  for (int g = 0; g < mjNGROUP; ++g) opt_.geomgroup[g] = g <= 2 ? 1 : 0;

  mjv_makeScene(m_, &scene_, kMaxGeom);
  try {
    mjr_makeContext(m_, &con_, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    if (con_.currentBuffer != mjFB_OFFSCREEN)
      throw std::runtime_error("renderer: offscreen framebuffer not available");
  } catch (...) {
    mjr_freeContext(&con_);
    mjv_freeScene(&scene_);
    throw;
  }
  scratch_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
}

OffscreenRenderer::~OffscreenRenderer() {
  try {
    gl_->makeCurrent();
  } catch (...) {
    // Freeing GL objects without the context current is harmless for a context being destroyed.
  }
  mjr_freeContext(&con_);
  mjv_freeScene(&scene_);
  gl_.reset();
}

void OffscreenRenderer::setGeomGroupVisible(int group, bool visible) {
  if (group < 0 || group >= mjNGROUP)
    throw std::out_of_range("geom group " + std::to_string(group) + " out of range");
  opt_.geomgroup[group] = visible ? 1 : 0;
}

bool OffscreenRenderer::geomGroupVisible(int group) const {
  if (group < 0 || group >= mjNGROUP)
    throw std::out_of_range("geom group " + std::to_string(group) + " out of range");
  return opt_.geomgroup[group] != 0;
}

Image OffscreenRenderer::render(const mjData* d, const CameraSpec& spec,
                                const std::vector<std::string>& overlayLines) {
  if (!d) throw std::invalid_argument("OffscreenRenderer::render: null data");

  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (!spec.cameraName.empty()) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = sim::requireId(m_, mjOBJ_CAMERA, spec.cameraName, where_);
  } else {
    mjv_defaultFreeCamera(m_, &cam);  // frames the model: stat.center, 1.5 * stat.extent
    if (spec.lookat)
      for (int i = 0; i < 3; ++i) cam.lookat[i] = (*spec.lookat)[i];
    if (spec.distance) cam.distance = *spec.distance;
    if (spec.azimuth) cam.azimuth = *spec.azimuth;
    if (spec.elevation) cam.elevation = *spec.elevation;
  }

  gl_->makeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);

  // mjv_updateScene only reads mjData, but its C signature is non-const.
  mjv_updateScene(m_, const_cast<mjData*>(d), &opt_, nullptr, &cam, mjCAT_ALL, &scene_);
  if (!extraGeoms_.empty()) {
    if (scene_.ngeom + static_cast<int>(extraGeoms_.size()) > scene_.maxgeom) {
      mjv_freeScene(&scene_);
      mjv_makeScene(m_, &scene_, kMaxGeom + static_cast<int>(extraGeoms_.size()));
      mjv_updateScene(m_, const_cast<mjData*>(d), &opt_, nullptr, &cam, mjCAT_ALL, &scene_);
    }
    std::memcpy(scene_.geoms + scene_.ngeom, extraGeoms_.data(), extraGeoms_.size() * sizeof(mjvGeom));
    scene_.ngeom += static_cast<int>(extraGeoms_.size());
  }
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &con_);

  if (!overlayLines.empty()) {
    std::string text;
    for (size_t i = 0; i < overlayLines.size(); ++i) {
      if (i) text += '\n';
      text += overlayLines[i];
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text.c_str(), nullptr, &con_);
  }

  mjr_readPixels(scratch_.data(), nullptr, viewport, &con_);

  // OpenGL's origin is bottom-left: flip to rows top-to-bottom.
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgb.resize(scratch_.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y)
    std::memcpy(img.rgb.data() + static_cast<size_t>(y) * row,
                scratch_.data() + static_cast<size_t>(height_ - 1 - y) * row, row);
  return img;
}

}  // namespace tangle::render
