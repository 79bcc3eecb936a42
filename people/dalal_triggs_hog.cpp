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

// L2-Hys of one block as OpenCV: v / (‖v‖ + 0.1 · 36), clipped at 0.2, then v / (‖v‖ + 1e-3).
void NormalizeL2Hys(float* v) {
  float sum = 0.0f;
  for (int i = 0; i < DalalTriggsHog::kBlockValues; ++i) sum += v[i] * v[i];
  float scale = 1.0f / (std::sqrt(sum) + 0.1f * DalalTriggsHog::kBlockValues);
  sum = 0.0f;
  for (int i = 0; i < DalalTriggsHog::kBlockValues; ++i) {
    v[i] = std::min(v[i] * scale, 0.2f);
    sum += v[i] * v[i];
  }
  scale = 1.0f / (std::sqrt(sum) + 1e-3f);
  for (int i = 0; i < DalalTriggsHog::kBlockValues; ++i) v[i] *= scale;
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

// One pixel row's votes along x into per-block, per-cell-column slots (12 per cell: bin b gets
// low, slot b + 1 gets high, slot 9 stands for bin 0). Slot layout: [block bx + 1][cx][12];
// w = 8 · (nbx + 1) pixels. (Copies for even and odd x, against store-to-load waits between
// neighbours of one bin, measured no faster on 89 × 179 px: 381 vs 377 µs.)
PPTRACK_VECTOR_CLONES
void AlongX(const std::int32_t* __restrict bin, const float* __restrict low,
            const float* __restrict high, const float (&a)[2][16], int nbx,
            float* __restrict slots) {
  constexpr int kCellSlots = 2 * kLanes;
  // a_0(j) is 0 from j = 12 on and a_1(j) below j = 4: three weights per pixel. Offset j0 of
  // cell column kx is offset j0 of block kx ("cur") and j0 + 8 of block kx − 1 ("prev").
  for (int kx = 0; kx <= nbx; ++kx) {
    float* const cur_block = slots + (kx + 1) * kCellSlots;
    float* const prev_block = slots + kx * kCellSlots;
#pragma GCC unroll 8  // so that j0, its weights and which cells it feeds are constants
    for (int j0 = 0; j0 < kCell; ++j0) {
      const int x = kx * kCell + j0;
      float* cur = cur_block + bin[x];
      float* prev = prev_block + bin[x];
      const float lo = low[x], hi = high[x];
      cur[0] += a[0][j0] * lo;
      cur[1] += a[0][j0] * hi;
      if (j0 < 4) {  // offsets 8–11 of the block to the left still weigh in its cell column 0
        prev[0] += a[0][j0 + kCell] * lo;
        prev[1] += a[0][j0 + kCell] * hi;
      } else {  // offsets 4–7 weigh in this block's cell column 1 too
        cur[kLanes] += a[1][j0] * lo;
        cur[kLanes + 1] += a[1][j0] * hi;
      }
      prev[kLanes] += a[1][j0 + kCell] * lo;
      prev[kLanes + 1] += a[1][j0 + kCell] * hi;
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
  // One pixel row's votes along x, per block column bx (slot bx + 1; slots 0 and nbx + 1 catch
  // the half blocks past either end) and cell column cx.
  const std::size_t cells_x = std::size_t(nbx + 2) * 2 * kLanes;
  ws->along_x.resize(cells_x);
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

    for (int r = 0; r < kCell; ++r) {
      // 4. Along x: pixel j of a block weighs a_0(j) in cell column 0 and a_1(j) in 1. Offset j0
      // of cell column kx is offset j0 of block kx and j0 + 8 of block kx − 1.
      std::fill(ws->along_x.begin(), ws->along_x.end(), 0.0f);
      AlongX(bin + r * w, low + r * w, high + r * w, along_, nbx, ws->along_x.data());
      // 5. Along y: row r of cell row k is row r of block row k and row r + 8 of block row k − 1.
      const float* row = ws->along_x.data() + 2 * kLanes;  // from block 0 on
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
    for (int bx = 0; bx < nbx; ++bx) {
      float* block = ws->blocks.data() + (std::size_t(bx) * nby + by) * kBlockValues;
      for (int cx = 0; cx < 2; ++cx)
        for (int cy = 0; cy < 2; ++cy) {
          const float* s = sums(by, cy) + (std::size_t(bx) * 2 + cx) * kLanes;
          float* cell = block + (cx * 2 + cy) * kBins;
          cell[0] = s[0] + s[kBins];
          for (int b = 1; b < kBins; ++b) cell[b] = s[b];
        }
      NormalizeL2Hys(block);
    }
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
