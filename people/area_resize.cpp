#include "people/area_resize.hpp"

#include <algorithm>
#include <cmath>

#include "people/vector_clones.hpp"

namespace pptrack {
namespace {

// Two source rows summed along x: out[3d + c] = Σ_k w[d, k] · src[3 · i[d, k] + c], k
// ascending, each product rounded before it is added (no fused multiply-add: the file is built
// with -ffp-contract=off), from 0. The rows are first made float; then a destination pixel's
// three channels of both rows are summed as one 8-float vector, a 4-float half for each row (the
// fourth lane is the next pixel's red, written and then overwritten by the next pixel: each
// `out` has one float to spare), lane for lane the same operations as three scalar sums.
using Float4 = float __attribute__((vector_size(16)));
using Float8 = float __attribute__((vector_size(32)));

PPTRACK_VECTOR_CLONES
void ToFloat(const std::uint8_t* __restrict src, float* __restrict out, int n) {
  for (int i = 0; i < n; ++i) out[i] = float(src[i]);
}

template <int kTaps>
__attribute__((always_inline)) inline void SumTwoRowsFixed(const float* __restrict a,
                                                           const float* __restrict b,
                                                           const int* __restrict index,
                                                           const float* __restrict weight, int taps,
                                                           int width, float* __restrict out_a,
                                                           float* __restrict out_b) {
  const int n = kTaps > 0 ? kTaps : taps;
  for (int d = 0; d < width; ++d) {
    Float8 sum = {};
    for (int k = 0; k < n; ++k) {
      Float4 pa, pb;
      __builtin_memcpy(&pa, a + 3 * index[d * n + k], sizeof(pa));
      __builtin_memcpy(&pb, b + 3 * index[d * n + k], sizeof(pb));
      sum = sum + __builtin_shufflevector(pa, pb, 0, 1, 2, 3, 4, 5, 6, 7) * weight[d * n + k];
    }
    const Float4 sa = __builtin_shufflevector(sum, sum, 0, 1, 2, 3);
    const Float4 sb = __builtin_shufflevector(sum, sum, 4, 5, 6, 7);
    __builtin_memcpy(out_a + 3 * d, &sa, sizeof(sa));
    __builtin_memcpy(out_b + 3 * d, &sb, sizeof(sb));
  }
}

// Unrolled for the tap counts of factors up to 3; more taps (a region past the image's edge,
// shrunk from a coarse level) take the loop.
PPTRACK_VECTOR_CLONES
void SumTwoRows(const float* a, const float* b, const int* index, const float* weight, int taps,
                int width, float* out_a, float* out_b) {
  switch (taps) {
    case 2:
      return SumTwoRowsFixed<2>(a, b, index, weight, taps, width, out_a, out_b);
    case 3:
      return SumTwoRowsFixed<3>(a, b, index, weight, taps, width, out_a, out_b);
    case 4:
      return SumTwoRowsFixed<4>(a, b, index, weight, taps, width, out_a, out_b);
    default:
      return SumTwoRowsFixed<0>(a, b, index, weight, taps, width, out_a, out_b);
  }
}

// acc = w · row (first) or acc += w · row, over n floats.
PPTRACK_VECTOR_CLONES
void Weigh(const float* __restrict row, float w, bool first, float* __restrict acc, int n) {
  if (first) {
    for (int i = 0; i < n; ++i) acc[i] = w * row[i];
  } else {
    for (int i = 0; i < n; ++i) acc[i] = acc[i] + w * row[i];
  }
}

// Round to nearest, half to even (as OpenCV's saturate_cast<uchar>(float)), clamped to [0, 255].
PPTRACK_VECTOR_CLONES
void Round(const float* __restrict acc, std::uint8_t* __restrict out, int n) {
  for (int i = 0; i < n; ++i)
    out[i] = std::uint8_t(std::clamp(std::nearbyint(acc[i]), 0.0f, 255.0f));
}

}  // namespace

bool AreaResizer::Handles(int src_width, int src_height, int dst_width, int dst_height) {
  if (src_width <= 0 || src_height <= 0 || dst_width <= 0 || dst_height <= 0) return false;
  if (dst_width > src_width || dst_height > src_height) return false;
  // OpenCV's factor is 1 / (dst / src); it takes its whole-number path when both factors are
  // within DBL_EPSILON of whole numbers.
  const double sx = 1.0 / (double(dst_width) / src_width);
  const double sy = 1.0 / (double(dst_height) / src_height);
  const auto whole = [](double s) { return std::abs(s - std::round(s)) < 2.220446049250313e-16; };
  return !(whole(sx) && whole(sy));
}

// The weights of one axis: destination d spans source [d·s, d·s + s); its pixels are a partly
// covered one on the left (if more than 1e-3 of it), the wholly covered ones, and a partly
// covered one on the right, each weighing its covered length over the span's (the last span cut
// at the image's end) — computed in double, as OpenCV computes its tables.
void AreaResizer::Table(int src_size, int dst_size, Axis* axis) {
  const double scale = 1.0 / (double(dst_size) / src_size);
  // A span of s ≥ 1 source pixels touches at most ⌈s⌉ + 1 of them.
  const int most = std::max(1, int(std::ceil(scale)) + 1);
  axis->taps = most;
  axis->index.assign(std::size_t(dst_size) * most, 0);
  axis->weight.assign(std::size_t(dst_size) * most, 0.0f);
  int used = 1;
  for (int d = 0; d < dst_size; ++d) {
    const double f1 = d * scale, f2 = f1 + scale;
    const double cell = std::min(scale, src_size - f1);
    const int s2 = std::min(int(std::floor(f2)), src_size - 1);
    const int s1 = std::min(int(std::ceil(f1)), s2);
    int* index = axis->index.data() + std::size_t(d) * most;
    float* weight = axis->weight.data() + std::size_t(d) * most;
    int n = 0;
    if (s1 - f1 > 1e-3) index[n] = s1 - 1, weight[n++] = float((s1 - f1) / cell);
    for (int s = s1; s < s2; ++s) index[n] = s, weight[n++] = float(1.0 / cell);
    if (f2 - s2 > 1e-3)
      index[n] = s2, weight[n++] = float(std::min(std::min(f2 - s2, 1.0), cell) / cell);
    if (n == 0) index[n++] = s2;  // no area (cannot happen for a factor ≥ 1): weight 0
    for (int k = n; k < most; ++k) index[k] = index[n - 1];  // padding: weight 0, in range
    used = std::max(used, n);
  }
  // Fewer taps when no pixel needs them all (SumTwoRows is unrolled for each count).
  if (used < most) {
    for (int d = 0; d < dst_size; ++d)
      for (int k = 0; k < used; ++k) {
        axis->index[std::size_t(d) * used + k] = axis->index[std::size_t(d) * most + k];
        axis->weight[std::size_t(d) * used + k] = axis->weight[std::size_t(d) * most + k];
      }
    axis->taps = used;
    axis->index.resize(std::size_t(dst_size) * used);
    axis->weight.resize(std::size_t(dst_size) * used);
  }
}

bool AreaResizer::Resize(const std::uint8_t* src, int src_width, int src_height,
                         std::size_t src_step, std::uint8_t* dst, int dst_width, int dst_height,
                         std::size_t dst_step) {
  return ResizeRegion(src, src_width, src_height, src_step, 0, 0, src_width, src_height, dst,
                      dst_width, dst_height, dst_step);
}

bool AreaResizer::ResizeRegion(const std::uint8_t* image, int image_width, int image_height,
                               std::size_t step, int x, int y, int width, int height,
                               std::uint8_t* dst, int dst_width, int dst_height,
                               std::size_t dst_step) {
  if (!Handles(width, height, dst_width, dst_height)) return false;
  if (image_width <= 0 || image_height <= 0 || x >= image_width || y >= image_height ||
      x + width <= 0 || y + height <= 0)
    return false;
  if (width != table_src_w_ || dst_width != table_dst_w_) {
    Table(width, dst_width, &x_);
    table_src_w_ = width;
    table_dst_w_ = dst_width;
  }
  if (height != table_src_h_ || dst_height != table_dst_h_) {
    Table(height, dst_height, &y_);
    table_src_h_ = height;
    table_dst_h_ = dst_height;
  }
  // BORDER_REPLICATE: region index i is image index clamp(origin + i); the indices stay in
  // ascending order, so the image columns and rows read are the spans between the first's and
  // the last's.
  const auto column = [&](int i) { return std::clamp(x + i, 0, image_width - 1); };
  const auto image_row = [&](int i) { return std::clamp(y + i, 0, image_height - 1); };
  const int first_col = column(x_.index.front()), last_col = column(x_.index.back());
  columns_.resize(x_.index.size());
  for (std::size_t i = 0; i < x_.index.size(); ++i) columns_[i] = column(x_.index[i]) - first_col;
  const int first_row = image_row(y_.index.front()), last_row = image_row(y_.index.back());

  const int n = 3 * dst_width;
  // Every image row some destination row reads, summed along x once, two at a time (each with a
  // float to spare: SumTwoRows writes one past a row's end); the part of two rows that is read as
  // float, each read one past its end.
  const int rows = last_row - first_row + 1;
  const std::size_t row_stride = std::size_t(n) + 1;
  rows_.resize(std::size_t(rows) * row_stride + n + 1);
  float* const acc = rows_.data() + std::size_t(rows) * row_stride;
  const int read = 3 * (last_col - first_col + 1);
  row_.assign(2 * (std::size_t(read) + 1), 0.0f);
  float* const row_a = row_.data();
  float* const row_b = row_a + read + 1;
  const auto pixels = [&](int r) {
    return image + std::size_t(r) * step + 3 * std::size_t(first_col);
  };
  const auto sums = [&](int r) { return rows_.data() + std::size_t(r - first_row) * row_stride; };
  int r = first_row;
  for (; r + 1 <= last_row; r += 2) {
    ToFloat(pixels(r), row_a, read);
    ToFloat(pixels(r + 1), row_b, read);
    SumTwoRows(row_a, row_b, columns_.data(), x_.weight.data(), x_.taps, dst_width, sums(r),
               sums(r + 1));
  }
  if (r <= last_row) {  // the last of an odd count, with itself; the copy goes to acc, unused yet
    ToFloat(pixels(r), row_a, read);
    SumTwoRows(row_a, row_a, columns_.data(), x_.weight.data(), x_.taps, dst_width, sums(r), acc);
  }
  for (int d = 0; d < dst_height; ++d) {
    for (int k = 0; k < y_.taps; ++k) {
      const std::size_t i = std::size_t(d) * y_.taps + k;
      const float w = y_.weight[i];
      if (k > 0 && w == 0.0f) break;  // the padding: adding 0 · row changes nothing
      Weigh(sums(image_row(y_.index[i])), w, k == 0, acc, n);
    }
    Round(acc, dst + std::size_t(d) * dst_step, n);
  }
  return true;
}

}  // namespace pptrack
