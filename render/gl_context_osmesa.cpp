// OSMesa backend of GlContext. The ONLY translation unit that includes OSMesa headers.
#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl_context.hpp"

namespace tangle::render {

GlContext::~GlContext() = default;

namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int width, int height) : width_(width), height_(height) {
    if (width <= 0 || height <= 0)
      throw std::runtime_error("OSMesa: invalid framebuffer size " + std::to_string(width) +
                               "x" + std::to_string(height));
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, /*depthBits=*/24, /*stencilBits=*/8,
                                  /*accumBits=*/0, /*sharelist=*/nullptr);
    if (!ctx_) throw std::runtime_error("OSMesa: OSMesaCreateContextExt failed");
    buffer_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
    try {
      makeCurrent();
    } catch (...) {
      OSMesaDestroyContext(ctx_);
      throw;
    }
  }

  ~OsmesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx_);
  }

  void makeCurrent() override {
    if (OSMesaGetCurrentContext() == ctx_) return;
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
  }

  void finish() override { glFinish(); }

  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  int width_, height_;
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;  // the context's default framebuffer (RGBA8)
};

}  // namespace

std::unique_ptr<GlContext> makeOffscreenGlContext(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

void preferRasterizingOnCallingThread() {
  // llvmpipe's default is one rasterizer thread per core per context: with one context per core
  // already busy that only adds hand-offs between threads.
  ::setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
}

}  // namespace tangle::render
