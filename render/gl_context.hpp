#pragma once
// The platform-specific OpenGL context, isolated behind a tiny interface.
//
// MuJoCo's renderer (mjr_*) needs *some* current OpenGL context; libmujoco links no GL library
// and resolves GL entry points at mjr_makeContext through whatever loader is present in the
// process (eglGetProcAddress, then OSMesaGetProcAddress, then GLX). Today the only backend is
// OSMesa (gl_context_osmesa.cpp, the single file that includes OSMesa headers). Mesa 25 dropped
// OSMesa, so an EGL backend (gl_context_egl.cpp) implementing this same interface is the
// planned replacement; nothing outside that file has to change.
//
// Threading: a GlContext is bound to the thread that created it. OSMesa is single-threaded:
// create, use and destroy every context from one thread.
#include <memory>

namespace tangle::render {

class GlContext {
 public:
  virtual ~GlContext();  // releases the context (and its default framebuffer)
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes this context current on the calling thread (cheap if it already is).
  virtual void makeCurrent() = 0;
  // Waits until every GL command issued on this context is done (glFinish): a stage timer
  // around draw calls then measures the drawing, not just the queueing.
  virtual void finish() = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;

 protected:
  GlContext() = default;
};

// Creates an off-screen context with its own RGBA8 default framebuffer of the given size,
// 24-bit depth and 8-bit stencil, and makes it current. Throws std::runtime_error on failure.
std::unique_ptr<GlContext> makeOffscreenGlContext(int width, int height);

// Asks the GL implementation to rasterize on the thread that draws, without helper threads, for
// processes that draw on several contexts at once (one thread each). OSMesa/llvmpipe: sets
// LP_NUM_THREADS=0 unless the user set it; llvmpipe reads it once, when the process makes its
// first context, so later calls change nothing.
void preferRasterizingOnCallingThread();

}  // namespace tangle::render
