#pragma once
// Post-process anti-aliasing of a rendered image on the CPU, after the method of FXAA (T. Lottes,
// "FXAA", NVIDIA white paper, 2009): find pixels on a luma edge, estimate the edge's direction
// from the 3x3 neighbourhood, and blend samples taken along it.
//
// Why: llvmpipe's multisampling costs ~60 ms of CPU per 640x480 frame of our scene whatever the
// sample count (2 and 4 cost the same), this ~2 ms (docs/rendering.md). It smooths the stairs of
// polygon edges; it does not recover sub-pixel detail the way multisampling does.
#include "render/renderer.hpp"

namespace tangle::render {

// Tuning constants (FXAA's names), in luma units of [0, 1] and pixels.
struct EdgeSmoothing {
  float edgeThreshold = 1.0f / 4;      // local contrast, relative to the brightest neighbour, that is an edge
  float edgeThresholdMin = 1.0f / 24;  // ... and at least this (dark regions: noise, not edges)
  float reduceMul = 1.0f / 8;          // damping of the direction estimate on faint edges
  float reduceMin = 1.0f / 128;
  float spanMax = 8;                   // farthest sample along the edge (pixels)
};

// Returns `img` anti-aliased (same size). Pixels off any edge are copied unchanged.
Image smoothEdges(const Image& img, const EdgeSmoothing& params = {});

}  // namespace tangle::render
