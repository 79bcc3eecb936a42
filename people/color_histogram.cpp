#include "people/color_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "people/vector_clones.hpp"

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

namespace {

// ColorHistogram::BinsOf, here so that it can be built twice (a member function cannot).
PPTRACK_VECTOR_CLONES
void BinRow(const std::uint8_t* __restrict rgb, int n, std::int32_t* __restrict bins) {
  constexpr int kHueBins = ColorHistogram::kHueBins, kSatBins = ColorHistogram::kSatBins,
                kGreyBins = ColorHistogram::kGreyBins;
  for (int i = 0; i < n; ++i) {
    const float r = rgb[3 * i] / 255.0f, g = rgb[3 * i + 1] / 255.0f, b = rgb[3 * i + 2] / 255.0f;
    const float v = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b)), c = v - mn;
    const float s = c / (v > 0 ? v : 1.0f);  // 0 for black, as BinOf's
    const bool grey = (s < 0.2f) | (v < 0.15f);
    // Every branch of BinOf computed, then chosen. A grey pixel's hue is not used: its divisor
    // is made 1 so that no lane divides by 0. fmod(y, 6) of y in [5, 7] is y − 6 from 6 on,
    // exactly (Sterbenz).
    const float cc = grey ? 1.0f : c;
    const bool red = v == r, green = v == g;
    const float h0 = (red     ? g - b
                      : green ? b - r
                              : r - g) /
                         cc +
                     (red     ? 6.0f
                      : green ? 2.0f
                              : 4.0f);
    const float h0_6 = h0 - 6.0f;
    const float h = red && h0 >= 6.0f ? h0_6 : h0;
    const int hue = std::min(kHueBins - 1, int(h / 6.0f * kHueBins));
    const int sat = std::min(kSatBins - 1, int((s - 0.2f) / 0.8f * kSatBins));
    const int grey_bin = kHueBins * kSatBins + std::min(kGreyBins - 1, int(v * kGreyBins));
    bins[i] = grey ? grey_bin : hue * kSatBins + sat;
  }
}

}  // namespace

void ColorHistogram::BinsOf(const std::uint8_t* rgb, int n, std::int32_t* bins) {
  BinRow(rgb, n, bins);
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

// Epanechnikov weights of one row of the ellipse: w = 1 − r², r² = dx² + dy², 0 outside (r² ≥ 1).
PPTRACK_VECTOR_CLONES
void RowWeights(const float* __restrict dx2, float dy2, int n, float* __restrict w) {
  for (int i = 0; i < n; ++i) {
    const float r2 = dx2[i] + dy2;
    w[i] = r2 < 1.0f ? 1.0f - r2 : 0.0f;
  }
}

// Weights of the pixels whose depth z[i · stride] is not within `tolerance` of `z0` (NaN: none)
// set to 0.
PPTRACK_VECTOR_CLONES
void KeepNear(const float* __restrict z, std::size_t stride, float z0, float tolerance, int n,
              float* __restrict w) {
  for (int i = 0; i < n; ++i)
    w[i] = std::fabs(z[std::size_t(i) * stride] - z0) <= tolerance ? w[i] : 0.0f;
}

// Weights of the pixels whose mask is 0 set to 0.
PPTRACK_VECTOR_CLONES
void KeepMasked(const std::uint8_t* __restrict mask, int n, float* __restrict w) {
  for (int i = 0; i < n; ++i) w[i] = mask[i] != 0 ? w[i] : 0.0f;
}

// Eq. (4) of cooperative-surveillance.txt / Comaniciu et al.: each pixel of the ellipse inscribed
// in `box` that keep_row leaves adds the Epanechnikov profile 1 − r² to its bin. Row by row: the
// weights and the bins of a row at once (vectorised), then summed pixel by pixel in the order of
// a plain loop over the box (so the sums round as they always did). keep_row(v, u0, n, w) sets to
// 0 the weights of the row's pixels not to count.
template <class KeepRow>
ColorHistogram Accumulate(const RgbImage& image, const ImageBox& box, KeepRow keep_row) {
  ColorHistogram h;
  if (image.empty() || !(box.width > 1) || !(box.height > 1)) return h;
  const float cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  const float ax = box.width / 2, ay = box.height / 2;
  const int u0 = std::max(0, int(std::floor(box.x))),
            u1 = std::min(image.width - 1, int(box.x + box.width));
  const int v0 = std::max(0, int(std::floor(box.y))),
            v1 = std::min(image.height - 1, int(box.y + box.height));
  if (u1 < u0 || v1 < v0) return h;
  const int n = u1 - u0 + 1;
  std::vector<float> dx2(std::size_t(n), 0.0f), w(std::size_t(n), 0.0f);
  std::vector<std::int32_t> bins(std::size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    const float dx = (float(u0 + i) - cx) / ax;
    dx2[std::size_t(i)] = dx * dx;
  }
  // The total and the sum of the bin of the current run of pixels (neighbours mostly share a
  // bin) are kept in registers, each still summed pixel by pixel: a sum through memory would wait
  // for its own store at every pixel.
  float mass = 0.0f, run = 0.0f;
  int run_bin = 0;
  for (int v = v0; v <= v1; ++v) {
    const float dy = (float(v) - cy) / ay;
    RowWeights(dx2.data(), dy * dy, n, w.data());
    // The ellipse's span of the row (its weights > 0 are contiguous): only there are the depths
    // read and the bins found.
    int first = 0, last = n - 1;
    while (first <= last && !(w[std::size_t(first)] > 0.0f)) ++first;
    while (last >= first && !(w[std::size_t(last)] > 0.0f)) --last;
    if (first > last) continue;
    const int span = last - first + 1;
    keep_row(v, u0 + first, span, w.data() + first);
    ColorHistogram::BinsOf(image.At(u0 + first, v), span, bins.data() + first);
    for (int i = first; i <= last; ++i) {
      const float k = w[std::size_t(i)];  // > 0 exactly where counted: 1 − r² of r² < 1
      if (!(k > 0.0f)) continue;
      const int b = bins[std::size_t(i)];
      if (b != run_bin) {
        h.bins[std::size_t(run_bin)] = run;
        run_bin = b;
        run = h.bins[std::size_t(b)];
      }
      run += k;
      mass += k;
    }
  }
  h.bins[std::size_t(run_bin)] = run;
  h.mass = mass;
  if (h.mass > 0)
    for (float& b : h.bins) b /= h.mass;
  return h;
}

}  // namespace

ColorHistogram ComputeColorHistogram(const RgbImage& image, const ImageBox& box, const float* depth,
                                     float person_z_m, float depth_tolerance_m,
                                     std::size_t depth_stride) {
  if (!depth) return Accumulate(image, box, [](int, int, int, float*) {});
  return Accumulate(image, box, [&](int v, int u0, int n, float* w) {
    KeepNear(depth + (std::size_t(v) * image.width + u0) * depth_stride, depth_stride, person_z_m,
             depth_tolerance_m, n, w);
  });
}

ColorHistogram ComputeMaskedColorHistogram(const RgbImage& image, const ImageBox& box,
                                           const std::uint8_t* mask) {
  return Accumulate(image, box, [&](int v, int u0, int n, float* w) {
    KeepMasked(mask + std::size_t(v) * image.width + u0, n, w);
  });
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
