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
  int samples = 0;          // multisamples per pixel (MSAA) of the offscreen buffer; 0: no anti-aliasing
  bool reflection = false;  // mirror image of the scene in reflective floors (one more scene pass)
  bool skybox = true;       // the model's skybox texture behind the scene (else the clear colour)

  bool shadows() const { return shadowSize > 0; }
  bool operator==(const RenderQuality&) const = default;
};

// The presets by name: "draft", "default", "high" (see quality.cpp for what each costs).
// Unknown names throw InputError(where, "", "unknown quality 'x' (draft, default, high)").
RenderQuality renderQuality(const std::string& name, const std::string& where = "--quality");

// Names of the presets, cheapest first.
const std::vector<std::string>& renderQualityNames();

}  // namespace tangle::render
