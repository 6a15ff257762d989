#include "render/renderer.hpp"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <time.h>

#include "render/antialias.hpp"
#include "render/gl_context.hpp"
#include "sim/error.hpp"

namespace tangle::render {
namespace {

constexpr int kMaxGeom = 10000;  // big scenes: PR2 + ring capsules + card boxes, with room

}  // namespace

double threadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

RenderStageTimes& RenderStageTimes::operator+=(const RenderStageTimes& o) {
  upload += o.upload;
  draw += o.draw;
  overlay += o.overlay;
  readPixels += o.readPixels;
  smoothing += o.smoothing;
  frames += o.frames;
  return *this;
}

SceneRecorder::SceneRecorder(const mjModel* m, std::string where) : m_(m), where_(std::move(where)) {
  if (!m) throw std::invalid_argument("SceneRecorder: null model");
  sim::installMujocoHandlers();
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&opt_);
  for (int g = 0; g < mjNGROUP; ++g) opt_.geomgroup[g] = g <= 2 ? 1 : 0;
  mjv_makeScene(m_, &scene_, kMaxGeom);
}

SceneRecorder::~SceneRecorder() { mjv_freeScene(&scene_); }

void SceneRecorder::setGeomGroupVisible(int group, bool visible) {
  if (group < 0 || group >= mjNGROUP)
    throw std::out_of_range("geom group " + std::to_string(group) + " out of range");
  opt_.geomgroup[group] = visible ? 1 : 0;
}

bool SceneRecorder::geomGroupVisible(int group) const {
  if (group < 0 || group >= mjNGROUP)
    throw std::out_of_range("geom group " + std::to_string(group) + " out of range");
  return opt_.geomgroup[group] != 0;
}

void SceneRecorder::record(const mjData* d, const CameraSpec& spec, FrameScene& out) {
  if (!d) throw std::invalid_argument("SceneRecorder::record: null data");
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
  // mjv_updateScene only reads mjData, but its C signature is non-const.
  mjv_updateScene(m_, const_cast<mjData*>(d), &opt_, nullptr, &cam, mjCAT_ALL, &scene_);

  out.geoms.assign(scene_.geoms, scene_.geoms + scene_.ngeom);
  out.nlight = scene_.nlight;
  std::copy(scene_.lights, scene_.lights + mjMAXLIGHT, out.lights.begin());
  std::copy(scene_.camera, scene_.camera + 2, out.camera.begin());
  size_t skinFloats = 0;
  for (int i = 0; i < scene_.nskin; ++i) skinFloats += 3 * static_cast<size_t>(scene_.skinvertnum[i]);
  out.skinvert.assign(scene_.skinvert, scene_.skinvert + skinFloats);
  out.skinnormal.assign(scene_.skinnormal, scene_.skinnormal + skinFloats);
}

sim::ModelPtr OffscreenRenderer::renderModel(const mjModel* m, int width, int height,
                                             const std::optional<RenderQuality>& quality) {
  const bool small = m->vis.global.offwidth < width || m->vis.global.offheight < height;
  const bool otherQuality =
      quality && (m->vis.quality.shadowsize != quality->shadowSize || m->vis.quality.offsamples != quality->samples ||
                  (quality->slices > 0 && m->vis.quality.numslices != quality->slices) ||
                  (quality->stacks > 0 && m->vis.quality.numstacks != quality->stacks) ||
                  (quality->boxQuads > 0 && m->vis.quality.numquads != quality->boxQuads));
  if (!small && !otherQuality) return nullptr;
  sim::ModelPtr copy(mj_copyModel(nullptr, m));
  if (!copy) throw MujocoError("mj_copyModel failed");
  // The offscreen framebuffer MuJoCo allocates at mjr_makeContext is sized from the model; with
  // a quality given it is made exactly the image size (larger costs memory, not pixels).
  if (quality) {
    copy->vis.global.offwidth = width;
    copy->vis.global.offheight = height;
    copy->vis.quality.shadowsize = quality->shadowSize;
    copy->vis.quality.offsamples = quality->samples;
    if (quality->slices > 0) copy->vis.quality.numslices = quality->slices;
    if (quality->stacks > 0) copy->vis.quality.numstacks = quality->stacks;
    if (quality->boxQuads > 0) copy->vis.quality.numquads = quality->boxQuads;
  } else {
    copy->vis.global.offwidth = std::max(copy->vis.global.offwidth, width);
    copy->vis.global.offheight = std::max(copy->vis.global.offheight, height);
  }
  return copy;
}

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int width, int height, std::string where,
                                     std::optional<RenderQuality> quality)
    : m_(m), width_(width), height_(height), where_(std::move(where)), quality_(std::move(quality)),
      recorder_(m, where_) {
  if (width <= 0 || height <= 0)
    throw InputError(where_, "size",
                     "must be positive, got " + std::to_string(width) + "x" +
                         std::to_string(height));
  ownModel_ = renderModel(m, width, height, quality_);
  if (ownModel_) m_ = ownModel_.get();

  // mjr_makeContext loads MuJoCo's GL function table (process-wide): one context at a time.
  static std::mutex makeMutex;
  std::lock_guard<std::mutex> lock(makeMutex);
  // The GL context must be current before mjr_makeContext (which resolves GL functions).
  gl_ = makeOffscreenGlContext(width, height);

  mjv_defaultScene(&scene_);
  mjr_defaultContext(&con_);
  mjv_makeScene(m_, &scene_, kMaxGeom);
  if (quality_) {
    scene_.flags[mjRND_SHADOW] = quality_->shadows() ? 1 : 0;
    scene_.flags[mjRND_REFLECTION] = quality_->reflection ? 1 : 0;
    scene_.flags[mjRND_SKYBOX] = quality_->skybox ? 1 : 0;
  }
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
  recorder_.setGeomGroupVisible(group, visible);
}

bool OffscreenRenderer::geomGroupVisible(int group) const { return recorder_.geomGroupVisible(group); }

Image OffscreenRenderer::render(const mjData* d, const CameraSpec& spec,
                                const std::vector<std::string>& overlayLines) {
  if (!d) throw std::invalid_argument("OffscreenRenderer::render: null data");
  recorder_.record(d, spec, frame_);
  return render(frame_, overlayLines);
}

Image OffscreenRenderer::render(const FrameScene& frame, const std::vector<std::string>& overlayLines) {
  if (frame.geoms.size() > static_cast<size_t>(scene_.maxgeom))
    throw std::invalid_argument("OffscreenRenderer::render: " + std::to_string(frame.geoms.size()) +
                                " geoms, room for " + std::to_string(scene_.maxgeom));
  size_t skinFloats = 0;
  for (int i = 0; i < scene_.nskin; ++i) skinFloats += 3 * static_cast<size_t>(scene_.skinvertnum[i]);
  if (frame.skinvert.size() != skinFloats || frame.skinnormal.size() != skinFloats)
    throw std::invalid_argument("OffscreenRenderer::render: the scene's skins are not this model's");
  last_ = RenderStageTimes{};
  last_.frames = 1;
  const double t0 = threadCpuSeconds();
  // Decoration geoms go after the recorded ones; the scene grows when they do not fit.
  const size_t needed = frame.geoms.size() + extraGeoms_.size();
  if (needed > static_cast<size_t>(scene_.maxgeom)) {
    mjv_freeScene(&scene_);
    mjv_makeScene(m_, &scene_, static_cast<int>(needed));
  }
  std::copy(frame.geoms.begin(), frame.geoms.end(), scene_.geoms);
  std::copy(extraGeoms_.begin(), extraGeoms_.end(), scene_.geoms + frame.geoms.size());
  scene_.ngeom = static_cast<int>(needed);
  scene_.nlight = frame.nlight;
  std::copy(frame.lights.begin(), frame.lights.end(), scene_.lights);
  std::copy(frame.camera.begin(), frame.camera.end(), scene_.camera);
  std::copy(frame.skinvert.begin(), frame.skinvert.end(), scene_.skinvert);
  std::copy(frame.skinnormal.begin(), frame.skinnormal.end(), scene_.skinnormal);
  last_.upload = threadCpuSeconds() - t0;
  Image img = draw(overlayLines);
  total_ += last_;
  return img;
}

Image OffscreenRenderer::draw(const std::vector<std::string>& overlayLines) {
  gl_->makeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);

  const mjrRect viewport{0, 0, width_, height_};
  double t = threadCpuSeconds();
  auto lap = [&t](double& stage) {
    const double t1 = threadCpuSeconds();
    stage += t1 - t;
    t = t1;
  };
  mjr_render(viewport, &scene_, &con_);
  gl_->finish();
  lap(last_.draw);

  if (!overlayLines.empty()) {
    std::string text;
    for (size_t i = 0; i < overlayLines.size(); ++i) {
      if (i) text += '\n';
      text += overlayLines[i];
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text.c_str(), nullptr, &con_);
    gl_->finish();
  }
  lap(last_.overlay);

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
  lap(last_.readPixels);
  if (quality_ && quality_->smoothEdges) {
    img = smoothEdges(img);
    lap(last_.smoothing);
  }
  return img;
}

}  // namespace tangle::render
