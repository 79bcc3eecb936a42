#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pptrack {

/// @brief Dalal–Triggs HOG in OpenCV's default layout, scored by a linear SVM at every window of
/// an image, with every block histogram computed once.
///
/// The layout is `cv::HOGDescriptor()`'s: 64×128 window, 16×16 px blocks at an 8 px stride, 8×8 px
/// cells, 9 unsigned orientation bins, √ gamma, central differences taking per pixel the colour
/// channel of largest gradient, Gaussian block weighting (σ = 4) with bilinear interpolation
/// between the block's cells, L2-Hys normalisation (clip 0.2). The scores are those of
/// `cv::HOGDescriptor::detect` at an 8 px window stride, within float rounding (tests/
/// dalal_triggs_hog_test.cpp compares both on real frames).
///
/// What differs is the order of work. OpenCV visits each pixel once for each of the four blocks
/// it belongs to, adding it to up to four cells each time. Here the block weights are separated:
/// w(i, j → cx, cy) = a_cy(i) · a_cx(j), a_c(t) = exp(−(t − 8)² / 2σ²) · tent_c(t), so a pixel's
/// two bin votes are added once to the three (block column, cell column) sums of its row it
/// weighs in, and each row's sums, as dense vectors, to the three (block row, cell row) sums it
/// weighs in. Each block's 36 values are L2-Hys normalised
/// once, and a window's score is seven 540-float dot products (a column of 15 blocks each).
class DalalTriggsHog {
 public:
  static constexpr int kWindowWidth = 64, kWindowHeight = 128, kStride = 8, kBins = 9;
  static constexpr int kBlockValues = 36;  ///< 2 × 2 cells × 9 bins
  static constexpr int kWindowBlocksX = 7, kWindowBlocksY = 15;
  static constexpr int kDescriptorSize = 3780;  ///< kWindowBlocksX · kWindowBlocksY · 36

  /// @param svm the linear SVM in OpenCV's layout: 3780 weights, optionally then the bias (as
  ///            `cv::HOGDescriptor::getDefaultPeopleDetector()`); throws std::invalid_argument for
  ///            another size.
  explicit DalalTriggsHog(std::vector<float> svm);

  /// @brief Memory reused across calls (one per thread); its buffers grow to the largest image.
  struct Workspace {
    std::vector<float> planes;   ///< √I per channel, with a 1 px frame
    std::vector<float> band;     ///< 8 pixel rows: dx, dy, magnitude, angle, votes, bins
    std::vector<float> along_x;  ///< a cell row's 8 pixel rows' votes per block and cell column
    std::vector<float> sums;     ///< two block rows' cells, per cell row
    std::vector<float> blocks;   ///< normalised blocks, [bx][by][36]
    int blocks_x = 0, blocks_y = 0;
  };

  /// @brief Block histograms of a 3-channel 8-bit image (interleaved, `step` bytes per row), L2-Hys
  /// normalised; gradients at its edge see it reflected (as OpenCV's for a whole cv::Mat; of a
  /// view into a larger Mat OpenCV reads the pixels past the view's edge), in ws->blocks as
  /// [bx][by][36] with [cx][cy][bin] inside a block — the order of OpenCV's descriptor. An image
  /// under 16 px either way has no blocks.
  void ComputeBlocks(const std::uint8_t* pixels, int width, int height, std::size_t step,
                     Workspace* ws) const;

  /// @brief The SVM score (weights · descriptor + bias) of every 64×128 window at an 8 px stride,
  /// row by row (x fastest), as `cv::HOGDescriptor::detect` orders its hits; `*windows_x` gets
  /// the number per row. Empty when the image is smaller than a window.
  void ScoreWindows(const std::uint8_t* pixels, int width, int height, std::size_t step,
                    Workspace* ws, std::vector<float>* scores, int* windows_x = nullptr) const;

 private:
  std::vector<float> weights_;  ///< 3780, in descriptor order ([bx][by][36])
  float bias_ = 0.0f;
  float along_[2][16];  ///< a_c(t): Gaussian × tent weight of block offset t for cell c
};

}  // namespace pptrack
