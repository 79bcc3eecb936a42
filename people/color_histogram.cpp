#include "people/color_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace pptrack {

int ColorHistogram::BinOf(std::uint8_t r8, std::uint8_t g8, std::uint8_t b8) {
  const float r = r8 / 255.0f, g = g8 / 255.0f, b = b8 / 255.0f;
  const float v = std::max({r, g, b}), mn = std::min({r, g, b}), c = v - mn;
  const float s = v > 0 ? c / v : 0.0f;
  if (s < 0.2f || v < 0.15f)
    return kHueBins * kSatBins + std::min(kGreyBins - 1, int(v * kGreyBins));
  float h;  // [0, 6)
  if (v == r)
    h = std::fmod((g - b) / c + 6.0f, 6.0f);
  else if (v == g)
    h = (b - r) / c + 2.0f;
  else
    h = (r - g) / c + 4.0f;
  const int hb = std::min(kHueBins - 1, int(h / 6.0f * kHueBins));
  const int sb = std::min(kSatBins - 1, int((s - 0.2f) / 0.8f * kSatBins));
  return hb * kSatBins + sb;
}

void ColorHistogram::Blend(const ColorHistogram& other, float rate) {
  if (other.mass <= 0) return;
  if (mass <= 0) {
    *this = other;
    return;
  }
  for (int i = 0; i < kBins; ++i) bins[i] = (1 - rate) * bins[i] + rate * other.bins[i];
}

namespace {

// Eq. (4) of cooperative-surveillance.txt / Comaniciu et al.: each pixel of the ellipse inscribed
// in `box` for which keep(u, v) holds adds the Epanechnikov profile 1 − r² to its bin.
template <class Keep>
ColorHistogram Accumulate(const RgbImage& image, const ImageBox& box, Keep keep) {
  ColorHistogram h;
  if (image.empty() || !(box.width > 1) || !(box.height > 1)) return h;
  const float cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  const float ax = box.width / 2, ay = box.height / 2;
  const int u0 = std::max(0, int(std::floor(box.x))),
            u1 = std::min(image.width - 1, int(box.x + box.width));
  const int v0 = std::max(0, int(std::floor(box.y))),
            v1 = std::min(image.height - 1, int(box.y + box.height));
  for (int v = v0; v <= v1; ++v) {
    const float dy = (v - cy) / ay;
    for (int u = u0; u <= u1; ++u) {
      const float dx = (u - cx) / ax, r2 = dx * dx + dy * dy;
      if (r2 >= 1.0f || !keep(u, v)) continue;
      const std::uint8_t* px = image.At(u, v);
      const float k = 1.0f - r2;  // Epanechnikov profile
      h.bins[ColorHistogram::BinOf(px[0], px[1], px[2])] += k;
      h.mass += k;
    }
  }
  if (h.mass > 0)
    for (float& b : h.bins) b /= h.mass;
  return h;
}

}  // namespace

ColorHistogram ComputeColorHistogram(const RgbImage& image, const ImageBox& box, const float* depth,
                                     float person_z_m, float depth_tolerance_m) {
  if (!depth) return Accumulate(image, box, [](int, int) { return true; });
  return Accumulate(image, box, [&](int u, int v) {
    const float z = depth[std::size_t(v) * image.width + u];
    return std::fabs(z - person_z_m) <= depth_tolerance_m;
  });
}

ColorHistogram ComputeMaskedColorHistogram(const RgbImage& image, const ImageBox& box,
                                           const std::uint8_t* mask) {
  return Accumulate(image, box,
                    [&](int u, int v) { return mask[std::size_t(v) * image.width + u] != 0; });
}

float BhattacharyyaCoefficient(const ColorHistogram& p, const ColorHistogram& q) {
  float rho = 0;
  for (int i = 0; i < ColorHistogram::kBins; ++i) rho += std::sqrt(p.bins[i] * q.bins[i]);  // (16)
  return std::min(rho, 1.0f);
}

float BhattacharyyaDistance(const ColorHistogram& p, const ColorHistogram& q) {
  return std::sqrt(std::max(0.0f, 1.0f - BhattacharyyaCoefficient(p, q)));  // Eq. (17)
}

}  // namespace pptrack
