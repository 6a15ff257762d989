#include "render/quality.hpp"

#include "sim/error.hpp"

namespace tangle::render {
namespace {

// CPU per 640x480 frame of the TakeOut video under llvmpipe (docs/rendering.md, "Quality knobs").
const std::vector<RenderQuality>& presets() {
  static const std::vector<RenderQuality> table = {
      // No shadows, no anti-aliasing, no reflection: shapes and colours only.
      {"draft", /*shadowSize=*/0, /*samples=*/0, /*smoothEdges=*/false, /*reflection=*/false, /*skybox=*/true,
       /*slices=*/14, /*stacks=*/8, /*boxQuads=*/1, /*x264Preset=*/"ultrafast"},
      // Shadows and anti-aliasing kept; the floor's faint reflection (reflectance 0.05) dropped.
      {"default", /*shadowSize=*/2048, /*samples=*/0, /*smoothEdges=*/true, /*reflection=*/false, /*skybox=*/true,
       /*slices=*/20, /*stacks=*/12, /*boxQuads=*/1, /*x264Preset=*/"veryfast"},
      // The look of models/scene.xml before the presets: 4096 shadow map, 4x MSAA, reflection.
      {"high", /*shadowSize=*/4096, /*samples=*/4, /*smoothEdges=*/false, /*reflection=*/true, /*skybox=*/true,
       /*slices=*/0, /*stacks=*/0, /*boxQuads=*/0, /*x264Preset=*/"medium"},
  };
  return table;
}

}  // namespace

RenderQuality renderQuality(const std::string& name, const std::string& where) {
  for (const RenderQuality& q : presets())
    if (q.name == name) return q;
  std::string known;
  for (const std::string& n : renderQualityNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(where, "", "unknown quality '" + name + "' (" + known + ")");
}

const std::vector<std::string>& renderQualityNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const RenderQuality& q : presets()) v.push_back(q.name);
    return v;
  }();
  return names;
}

}  // namespace tangle::render
