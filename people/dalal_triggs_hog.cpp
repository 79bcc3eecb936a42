#include "people/dalal_triggs_hog.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <stdexcept>
#include <string>

#include "people/vector_clones.hpp"

namespace pptrack {
namespace {

constexpr int kBlock = 16, kCell = 8;
constexpr int kLanes = 12;  // slots per cell: 9 bins, slot 9 = bin 0 again (a vote never branches)

// √ gamma of Dalal & Triggs, each channel into its own plane: √ of an integer is correctly
// rounded, so these are the very values of OpenCV's table.
PPTRACK_VECTOR_CLONES
void SqrtPlanes(const std::uint8_t* __restrict rgb, float* __restrict p0, float* __restrict p1,
                float* __restrict p2, int n) {
  for (int x = 0; x < n; ++x) {
    p0[x] = std::sqrt(float(rgb[3 * x]));
    p1[x] = std::sqrt(float(rgb[3 * x + 1]));
    p2[x] = std::sqrt(float(rgb[3 * x + 2]));
  }
}

// Sum of a[i] · b[i] over n floats, in eight lanes the compiler keeps in one vector register.
inline __attribute__((always_inline)) float Dot(const float* a, const float* b, int n) {
  float lane[8] = {};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) lane[k] += a[i + k] * b[i + k];
  float s =
      ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
  for (; i < n; ++i) s += a[i] * b[i];
  return s;
}

// The windows' scores: bias + Σ over the window's 7 block columns of a 540-float dot product
// (blocks [bx][by][36], so a window's column of 15 blocks is contiguous, as is the SVM's).
PPTRACK_VECTOR_CLONES
void WindowScores(const float* __restrict blocks, int nby, const float* __restrict weights,
                  float bias, int nwx, int nwy, float* __restrict scores) {
  constexpr int column = DalalTriggsHog::kWindowBlocksY * DalalTriggsHog::kBlockValues;
  for (int wy = 0; wy < nwy; ++wy)
    for (int wx = 0; wx < nwx; ++wx) {
      double s = bias;
      for (int k = 0; k < DalalTriggsHog::kWindowBlocksX; ++k)
        s += Dot(blocks + (std::size_t(wx + k) * nby + wy) * DalalTriggsHog::kBlockValues,
                 weights + k * column, column);
      scores[wy * nwx + wx] = float(s);
    }
}

// One block row's blocks from its cell sums, each L2-Hys normalised as OpenCV: v / (‖v‖ + 0.1 ·
// 36), clipped at 0.2, then v / (‖v‖ + 1e-3). sum_cy: the sums of cell row cy, per block bx and
// cell column cx 12 slots (slot 9 is bin 0 again); block bx goes to first + bx · stride, its
// cells in OpenCV's order ([cx][cy][bin]). Eight blocks at a time, one in each lane: each lane's
// sums still take the block's values in order, as a block alone (a block's sum, each add waiting
// for the one before, used to cost more than its votes).
PPTRACK_VECTOR_CLONES
void NormalizedBlocks(const float* __restrict sum_cy0, const float* __restrict sum_cy1, int count,
                      float* __restrict first, std::size_t stride) {
  constexpr int n = DalalTriggsHog::kBlockValues, kBins = DalalTriggsHog::kBins, kGroup = 8;
  for (int g = 0; g < count; g += kGroup) {
    const int m = std::min(kGroup, count - g);
    float t[n][kGroup] = {};
    for (int b = 0; b < m; ++b)
      for (int cx = 0; cx < 2; ++cx)
        for (int cy = 0; cy < 2; ++cy) {
          const float* s = (cy == 0 ? sum_cy0 : sum_cy1) + (std::size_t(g + b) * 2 + cx) * kLanes;
          float(*cell)[kGroup] = t + (cx * 2 + cy) * kBins;
          cell[0][b] = s[0] + s[kBins];
          for (int k = 1; k < kBins; ++k) cell[k][b] = s[k];
        }
    float sum[kGroup] = {}, scale[kGroup];
    for (int i = 0; i < n; ++i)
      for (int b = 0; b < kGroup; ++b) sum[b] += t[i][b] * t[i][b];
    for (int b = 0; b < kGroup; ++b) {
      scale[b] = 1.0f / (std::sqrt(sum[b]) + 0.1f * n);
      sum[b] = 0.0f;
    }
    for (int i = 0; i < n; ++i)
      for (int b = 0; b < kGroup; ++b) {
        t[i][b] = std::min(t[i][b] * scale[b], 0.2f);
        sum[b] += t[i][b] * t[i][b];
      }
    for (int b = 0; b < kGroup; ++b) scale[b] = 1.0f / (std::sqrt(sum[b]) + 1e-3f);
    for (int b = 0; b < m; ++b)
      for (int i = 0; i < n; ++i) first[std::size_t(g + b) * stride + i] = t[i][b] * scale[b];
  }
}

// One row of the colour gradient: per pixel, the central differences of the channel with the
// largest squared magnitude, the lowest channel on a tie (as OpenCV's vectorised path). m, u, d:
// each channel's row through the pixels, one row up, one row down (m readable at −1 and w).
PPTRACK_VECTOR_CLONES
void GradientRow(const float* __restrict m0, const float* __restrict m1, const float* __restrict m2,
                 const float* __restrict u0, const float* __restrict u1, const float* __restrict u2,
                 const float* __restrict d0, const float* __restrict d1, const float* __restrict d2,
                 float* __restrict gx, float* __restrict gy, int w) {
  for (int x = 0; x < w; ++x) {
    float bx = m0[x + 1] - m0[x - 1], by = d0[x] - u0[x];
    float best = bx * bx + by * by;
    const float dx1 = m1[x + 1] - m1[x - 1], dy1 = d1[x] - u1[x];
    const float mag1 = dx1 * dx1 + dy1 * dy1;
    const bool take1 = mag1 > best;
    bx = take1 ? dx1 : bx;
    by = take1 ? dy1 : by;
    best = take1 ? mag1 : best;
    const float dx2 = m2[x + 1] - m2[x - 1], dy2 = d2[x] - u2[x];
    const bool take2 = dx2 * dx2 + dy2 * dy2 > best;
    gx[x] = take2 ? dx2 : bx;
    gy[x] = take2 ? dy2 : by;
  }
}

// Unsigned orientation in 9 bins of 20°, each vote split linearly between the two nearest bin
// centres: bin = ⌊θ · 9/π − ½⌋ mod 9 gets |g|·(1 − f), the next bin |g|·f (θ in [0, 2π)).
PPTRACK_VECTOR_CLONES
void Votes(const float* __restrict angle, const float* __restrict mag,
           std::int32_t* __restrict bins, float* __restrict low, float* __restrict high, int n) {
  const int nbins = DalalTriggsHog::kBins;
  const float angle_scale = float(nbins / CV_PI);
  for (int i = 0; i < n; ++i) {
    const float a = angle[i] * angle_scale - 0.5f;
    int b = int(a);  // ⌊a⌋ (a > −1): truncation, one down for a negative fraction
    b -= a < float(b) ? 1 : 0;
    const float f = a - float(b);
    bins[i] = b < 0 ? b + nbins : b >= nbins ? b - nbins : b;
    low[i] = mag[i] * (1.0f - f);
    high[i] = mag[i] * f;
  }
}

// The votes along x of the band's 8 pixel rows, each row into its own per-block, per-cell-column
// slots (12 per cell: bin b gets low, slot b + 1 gets high, slot 9 stands for bin 0). Slot
// layout of a row: [block bx + 1][cx][12], `stride` floats a row; w = 8 · (nbx + 1) pixels.
// The rows are interleaved pixel by pixel: neighbours of one bin in a row add to the same slot,
// and with one row at a time each such add waited for the store before it (89 × 179 px: 41 % of
// the region's 103 µs, perf). Each slot still gets its row's adds in the same order.
using Float2 = float __attribute__((vector_size(8)));
// s[0] += v[0], s[1] += v[1], as one 2-float add.
inline __attribute__((always_inline)) void AddPair(float* s, Float2 v) {
  Float2 t;
  __builtin_memcpy(&t, s, sizeof(t));
  t += v;
  __builtin_memcpy(s, &t, sizeof(t));
}

PPTRACK_VECTOR_CLONES
void AlongX(const std::int32_t* __restrict bin, const float* __restrict low,
            const float* __restrict high, const float (&a)[2][16], int nbx, int w,
            float* __restrict slots, std::size_t stride) {
  constexpr int kCellSlots = 2 * kLanes;
  // a_0(j) is 0 from j = 12 on and a_1(j) below j = 4: three weights per pixel. Offset j0 of
  // cell column kx is offset j0 of block kx ("cur") and j0 + 8 of block kx − 1 ("prev").
  for (int kx = 0; kx <= nbx; ++kx) {
#pragma GCC unroll 8  // so that j0, its weights and which cells it feeds are constants
    for (int j0 = 0; j0 < kCell; ++j0) {
      const int x = kx * kCell + j0;
#pragma GCC unroll 8
      for (int q = 0; q < kCell; ++q) {
        float* const row = slots + q * stride;
        const int b = bin[q * w + x];
        float* cur = row + (kx + 1) * kCellSlots + b;
        float* prev = row + kx * kCellSlots + b;
        const Float2 v = {low[q * w + x], high[q * w + x]};
        AddPair(cur, a[0][j0] * v);
        if (j0 < 4) {  // offsets 8–11 of the block to the left still weigh in its cell column 0
          AddPair(prev, a[0][j0 + kCell] * v);
        } else {  // offsets 4–7 weigh in this block's cell column 1 too
          AddPair(cur + kLanes, a[1][j0] * v);
        }
        AddPair(prev + kLanes, a[1][j0 + kCell] * v);
      }
    }
  }
}

// s += a · v over n floats.
PPTRACK_VECTOR_CLONES
void Accumulate(const float* __restrict v, float a, float* __restrict s, int n) {
  for (int i = 0; i < n; ++i) s[i] += a * v[i];
}

}  // namespace

DalalTriggsHog::DalalTriggsHog(std::vector<float> svm) {
  if (svm.size() != std::size_t(kDescriptorSize) && svm.size() != std::size_t(kDescriptorSize) + 1)
    throw std::invalid_argument("DalalTriggsHog: the SVM has " + std::to_string(svm.size()) +
                                " values, not 3780 weights (+ 1 bias)");
  if (svm.size() > std::size_t(kDescriptorSize)) bias_ = svm.back();
  svm.resize(kDescriptorSize);
  weights_ = std::move(svm);
  // Block weight of offset t in [0, 16) for cell c: Gaussian exp(−(t − 8)² / 2σ²), σ = 4 (OpenCV's
  // winSigma = (16 + 16) / 8), times the tent of the cell centres at 3.5 and 11.5 px (bilinear
  // interpolation between the block's two cells; the outer quarter goes to the nearer cell only).
  const float sigma = 4.0f;
  for (int t = 0; t < kBlock; ++t) {
    const float d = float(t) - 0.5f * kBlock;
    const float gauss = std::exp(-d * d / (2.0f * sigma * sigma));
    const float pos = (float(t) + 0.5f) / kCell - 0.5f;  // in cells, 0 and 1 at the centres
    for (int c = 0; c < 2; ++c) along_[c][t] = gauss * std::max(0.0f, 1.0f - std::abs(pos - c));
  }
}

void DalalTriggsHog::ComputeBlocks(const std::uint8_t* pixels, int width, int height,
                                   std::size_t step, Workspace* ws) const {
  ws->blocks_x = width >= kBlock ? (width - kBlock) / kCell + 1 : 0;
  ws->blocks_y = height >= kBlock ? (height - kBlock) / kCell + 1 : 0;
  const int nbx = ws->blocks_x, nby = ws->blocks_y;
  ws->blocks.resize(std::size_t(nbx) * nby * kBlockValues);
  if (nbx == 0 || nby == 0) return;
  // Only the pixels some block covers; their neighbours come from the whole image.
  const int w = (nbx + 1) * kCell, h = (nby + 1) * kCell;

  // 1. √I per channel, with a frame of one pixel: OpenCV's BORDER_REFLECT_101 where the frame
  // lies outside the image, the image's own pixels where it does not.
  const int pw = w + 2, ph = h + 2;
  ws->planes.resize(std::size_t(3) * pw * ph);
  const std::size_t plane_size = std::size_t(pw) * ph;
  {
    auto reflect = [](int v, int size) { return v < 0 ? 1 : v >= size ? size - 2 : v; };
    const int x_first = reflect(-1, width), x_last = reflect(w, width);
    for (int py = 0; py < ph; ++py) {
      const std::uint8_t* src = pixels + step * reflect(py - 1, height);
      float* p0 = ws->planes.data() + std::size_t(py) * pw;
      float* p1 = p0 + plane_size;
      float* p2 = p1 + plane_size;
      SqrtPlanes(src + 3 * x_first, p0, p1, p2, 1);
      SqrtPlanes(src, p0 + 1, p1 + 1, p2 + 1, w);
      SqrtPlanes(src + 3 * x_last, p0 + w + 1, p1 + w + 1, p2 + w + 1, 1);
    }
  }

  // Per cell row of 8 pixel rows: gradients, orientations and votes of the band at once.
  const std::size_t band = std::size_t(kCell) * w;
  ws->band.resize(7 * band);
  float* const dx = ws->band.data();
  float* const dy = dx + band;
  float* const mag = dy + band;
  float* const angle = mag + band;
  float* const low = angle + band;
  float* const high = low + band;
  std::int32_t* const bin = reinterpret_cast<std::int32_t*>(high + band);
  static_assert(sizeof(float) == sizeof(std::int32_t));
  // Each of a cell row's 8 pixel rows' votes along x, per block column bx (slot bx + 1; slots 0
  // and nbx + 1 catch the half blocks past either end) and cell column cx.
  const std::size_t cells_x = std::size_t(nbx + 2) * 2 * kLanes;
  ws->along_x.resize(kCell * cells_x);
  // The sums of two block rows (even and odd by), per cell row cy, block bx and cell column cx.
  const std::size_t row_cells = std::size_t(nbx) * 2 * kLanes;
  ws->sums.assign(2 * 2 * row_cells, 0.0f);
  auto sums = [&](int by, int cy) {
    return ws->sums.data() + (std::size_t(by & 1) * 2 + cy) * row_cells;
  };

  for (int k = 0; k <= nby; ++k) {  // cell row k: pixel rows 8k … 8k + 7
    // 2. Central differences [−1, 0, 1] of √I; of the three channels, the one with the largest
    // squared magnitude.
    for (int r = 0; r < kCell; ++r) {
      const float* mid = ws->planes.data() + std::size_t(k * kCell + r + 1) * pw + 1;
      const float* up = mid - pw;
      const float* down = mid + pw;
      GradientRow(mid, mid + plane_size, mid + 2 * plane_size, up, up + plane_size,
                  up + 2 * plane_size, down, down + plane_size, down + 2 * plane_size, dx + r * w,
                  dy + r * w, w);
    }
    // 3. Magnitude and angle in [0, 2π) with OpenCV's own (vectorised) functions, those of its
    // cartToPolar, so that the orientations agree with HOGDescriptor's to its atan's last bit;
    // then the two bin votes of each pixel.
    cv::hal::magnitude32f(dx, dy, mag, int(band));
    cv::hal::fastAtan32f(dy, dx, angle, int(band), false);
    Votes(angle, mag, bin, low, high, int(band));

    // 4. Along x: pixel j of a block weighs a_0(j) in cell column 0 and a_1(j) in 1. Offset j0
    // of cell column kx is offset j0 of block kx and j0 + 8 of block kx − 1.
    std::fill(ws->along_x.begin(), ws->along_x.end(), 0.0f);
    AlongX(bin, low, high, along_, nbx, w, ws->along_x.data(), cells_x);
    for (int r = 0; r < kCell; ++r) {
      // 5. Along y: row r of cell row k is row r of block row k and row r + 8 of block row k − 1.
      const float* row = ws->along_x.data() + r * cells_x + 2 * kLanes;  // from block 0 on
      for (int cy = 0; cy < 2; ++cy) {
        if (k < nby && along_[cy][r] != 0.0f)
          Accumulate(row, along_[cy][r], sums(k, cy), int(row_cells));
        if (k >= 1 && along_[cy][r + kCell] != 0.0f)
          Accumulate(row, along_[cy][r + kCell], sums(k - 1, cy), int(row_cells));
      }
    }
    if (k == 0) continue;
    // 6. Block row k − 1 is complete: its cells in OpenCV's order ([cx][cy][bin], slot 9 folded
    // into bin 0), L2-Hys; its sums are cleared for block row k + 1.
    const int by = k - 1;
    NormalizedBlocks(sums(by, 0), sums(by, 1), nbx,
                     ws->blocks.data() + std::size_t(by) * kBlockValues,
                     std::size_t(nby) * kBlockValues);
    std::fill_n(sums(by, 0), 2 * row_cells, 0.0f);
  }
}

void DalalTriggsHog::ScoreWindows(const std::uint8_t* pixels, int width, int height,
                                  std::size_t step, Workspace* ws, std::vector<float>* scores,
                                  int* windows_x) const {
  scores->clear();
  const int nwx = width >= kWindowWidth ? (width - kWindowWidth) / kStride + 1 : 0;
  const int nwy = height >= kWindowHeight ? (height - kWindowHeight) / kStride + 1 : 0;
  if (windows_x) *windows_x = nwx;
  if (nwx == 0 || nwy == 0) return;
  ComputeBlocks(pixels, width, height, step, ws);
  scores->resize(std::size_t(nwx) * nwy);
  WindowScores(ws->blocks.data(), ws->blocks_y, weights_.data(), bias_, nwx, nwy, scores->data());
}

}  // namespace pptrack
