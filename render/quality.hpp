#pragma once
// Rendering quality presets: the knobs that decide what a frame costs under a software
// rasterizer (llvmpipe), chosen from the measurements in docs/rendering.md.
//
// MuJoCo reads the shadow-map size and the multisample count from the model at mjr_makeContext
// (m->vis.quality), and reflection / skybox / shadows from mjvScene::flags at every mjr_render:
// an OffscreenRenderer given a RenderQuality applies all of them (on a private model copy when
// the model's values differ), so the same run folder renders at any quality.
#include <string>
#include <vector>

namespace tangle::render {

struct RenderQuality {
  std::string name;
  int shadowSize = 0;       // texels per side of the shadow map; 0: no shadows
  int samples = 0;          // multisamples per pixel (MSAA) of the offscreen buffer; 0: none
  bool smoothEdges = false; // post-process anti-aliasing of the read-back image (antialias.hpp)
  bool reflection = false;  // mirror image of the scene in reflective floors (one more scene pass)
  bool skybox = true;       // the model's skybox texture behind the scene (else the clear colour)
  // Facets of MuJoCo's built-in spheres, capsules and cylinders (vis.quality.numslices /
  // numstacks, 28 / 16 by default); 0: the model's. Every facet is drawn once per pass.
  int slices = 0, stacks = 0;
  // Quads per side of each box face (vis.quality.numquads, 4 by default); 0: the model's. The
  // subdivision only samples per-vertex lighting more finely: with our directional lights 1
  // changes a few edge pixels and saves ~5 ms of a default frame (docs/rendering.md).
  int boxQuads = 0;
  std::string x264Preset = "medium";  // video encoder speed (same CRF quality; faster = larger file)

  bool shadows() const { return shadowSize > 0; }
  bool antiAliased() const { return samples > 0 || smoothEdges; }
  bool operator==(const RenderQuality&) const = default;
};

// The presets by name: "draft", "default", "high" (see quality.cpp for what each costs).
// Unknown names throw InputError(where, "", "unknown quality 'x' (draft, default, high)").
RenderQuality renderQuality(const std::string& name, const std::string& where = "--quality");

// Names of the presets, cheapest first.
const std::vector<std::string>& renderQualityNames();

}  // namespace tangle::render
