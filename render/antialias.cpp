#include "render/antialias.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace tangle::render {
namespace {

using Rgb = std::array<float, 3>;

float luma(const Rgb& c) { return (0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2]) * (1.0f / 255); }

class Sampler {
 public:
  explicit Sampler(const Image& img) : img_(img) {}

  // Bilinear sample at (x, y) in pixel units, pixel centres at integers, clamped to the image.
  Rgb at(float x, float y) const {
    x = std::clamp(x, 0.0f, static_cast<float>(img_.width - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(img_.height - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, img_.width - 1), y1 = std::min(y0 + 1, img_.height - 1);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const unsigned char* a = pixel(x0, y0);
    const unsigned char* b = pixel(x1, y0);
    const unsigned char* c = pixel(x0, y1);
    const unsigned char* d = pixel(x1, y1);
    Rgb out;
    for (int k = 0; k < 3; ++k) {
      const float top = static_cast<float>(a[k]) + fx * (static_cast<float>(b[k]) - static_cast<float>(a[k]));
      const float bottom = static_cast<float>(c[k]) + fx * (static_cast<float>(d[k]) - static_cast<float>(c[k]));
      out[k] = top + fy * (bottom - top);
    }
    return out;
  }

 private:
  const unsigned char* pixel(int x, int y) const {
    return &img_.rgb[(static_cast<size_t>(y) * static_cast<size_t>(img_.width) + static_cast<size_t>(x)) * 3];
  }
  const Image& img_;
};

}  // namespace

Image smoothEdges(const Image& img, const EdgeSmoothing& p) {
  const int w = img.width, h = img.height;
  if (w <= 0 || h <= 0 || img.rgb.size() != static_cast<size_t>(w) * static_cast<size_t>(h) * 3)
    throw std::invalid_argument("smoothEdges: malformed image");
  // Luma in 0..255 with a one-pixel border (edge pixels repeated), so the 3x3 reads need no clamps.
  const int stride = w + 2;
  std::vector<unsigned char> lum(static_cast<size_t>(stride) * static_cast<size_t>(h + 2));
  for (int y = 0; y < h + 2; ++y) {
    const int sy = std::clamp(y - 1, 0, h - 1);
    const unsigned char* src = &img.rgb[static_cast<size_t>(sy) * static_cast<size_t>(w) * 3];
    unsigned char* dst = &lum[static_cast<size_t>(y) * static_cast<size_t>(stride)];
    for (int x = 0; x < w; ++x) {
      const unsigned char* q = src + 3 * x;
      dst[x + 1] = static_cast<unsigned char>((77 * q[0] + 150 * q[1] + 29 * q[2]) >> 8);
    }
    dst[0] = dst[1];
    dst[w + 1] = dst[w];
  }
  const int minRange = static_cast<int>(std::ceil(p.edgeThresholdMin * 255));
  const int relative = static_cast<int>(std::lround(1.0f / p.edgeThreshold));  // range * relative < hi: flat

  Image out = img;
  const Sampler sample(img);
  constexpr float kUnit = 1.0f / 255;
  for (int y = 0; y < h; ++y) {
    const unsigned char* up = &lum[static_cast<size_t>(y) * static_cast<size_t>(stride) + 1];
    const unsigned char* mid = up + stride;
    const unsigned char* down = mid + stride;
    for (int x = 0; x < w; ++x) {
      const int m = mid[x], n = up[x], s = down[x], e = mid[x + 1], wl = mid[x - 1];
      const int hi = std::max({m, n, s, e, wl}), lo = std::min({m, n, s, e, wl});
      const int range = hi - lo;
      if (range < minRange || range * relative < hi) continue;  // flat: keep the pixel

      const float nw = up[x - 1] * kUnit, ne = up[x + 1] * kUnit, sw = down[x - 1] * kUnit, se = down[x + 1] * kUnit;
      // Along the edge: perpendicular to the luma gradient of the 2x2 corners (y points down).
      float dx = (nw + ne) - (sw + se);
      float dy = (ne + se) - (nw + sw);
      const float reduce = std::max((nw + ne + sw + se) * 0.25f * p.reduceMul, p.reduceMin);
      const float scale = 1.0f / (std::min(std::abs(dx), std::abs(dy)) + reduce);
      dx = std::clamp(dx * scale, -p.spanMax, p.spanMax);
      dy = std::clamp(dy * scale, -p.spanMax, p.spanMax);

      const float fx = static_cast<float>(x), fy = static_cast<float>(y);
      const Rgb a1 = sample.at(fx + dx * (1.0f / 3 - 0.5f), fy + dy * (1.0f / 3 - 0.5f));
      const Rgb a2 = sample.at(fx + dx * (2.0f / 3 - 0.5f), fy + dy * (2.0f / 3 - 0.5f));
      const Rgb b1 = sample.at(fx - dx * 0.5f, fy - dy * 0.5f);
      const Rgb b2 = sample.at(fx + dx * 0.5f, fy + dy * 0.5f);
      Rgb near, wide;
      for (int k = 0; k < 3; ++k) {
        near[k] = 0.5f * (a1[k] + a2[k]);
        wide[k] = 0.5f * near[k] + 0.25f * (b1[k] + b2[k]);
      }
      // The wide blend reached across another edge if its luma leaves the neighbourhood's range.
      const float lw = luma(wide);
      const float lmin = std::min({static_cast<float>(lo) * kUnit, nw, ne, sw, se});
      const float lmax = std::max({static_cast<float>(hi) * kUnit, nw, ne, sw, se});
      const Rgb& c = (lw < lmin || lw > lmax) ? near : wide;
      unsigned char* q = &out.rgb[(static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 3];
      for (int k = 0; k < 3; ++k) q[k] = static_cast<unsigned char>(std::clamp(c[k], 0.0f, 255.0f) + 0.5f);
    }
  }
  return out;
}

}  // namespace tangle::render
