#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pptrack {

/// @brief Area-averaging downscaling of an interleaved 8-bit 3-channel image, pixel for pixel
/// what `cv::resize(src, dst, size, 0, 0, cv::INTER_AREA)` gives when the image shrinks on both
/// axes by factors that are not both whole numbers (its general area path; OpenCV has a separate
/// one for whole factors, and interpolates instead when either axis grows).
///
/// Each destination pixel is the mean of the source area it covers: on each axis a destination
/// index d covers source [d·s, (d + 1)·s), s = source / destination size, and a source pixel
/// weighs the part of it inside that span over the span's length (cut where the image ends).
/// The arithmetic is OpenCV's, in its order, in float without fused multiply-adds: a row's
/// weighted sum along x taken left to right, the rows' sums weighted top to bottom, rounded to
/// the nearest integer (half to even). What differs is the work: OpenCV forms the sum along x
/// of a source row again for each destination row it weighs in, from a list of (source,
/// destination, weight) entries; here every row is summed once, with a fixed number of taps per
/// destination pixel, and the rows' sums are combined as dense vectors.
class AreaResizer {
 public:
  /// @brief Whether Resize handles these sizes (else use cv::resize): both factors ≥ 1, not both
  /// whole numbers, and neither size empty.
  static bool Handles(int src_width, int src_height, int dst_width, int dst_height);

  /// @brief Resizes `src` (`src_step` bytes a row) into `dst` (`dst_step` bytes a row); false
  /// and nothing written when !Handles(...).
  bool Resize(const std::uint8_t* src, int src_width, int src_height, std::size_t src_step,
              std::uint8_t* dst, int dst_width, int dst_height, std::size_t dst_step);

  /// @brief Resizes the region `x, y, width, height` of `image` (`image_width × image_height`,
  /// `step` bytes a row), which may reach past the image's edges, into `dst`: pixel for pixel
  /// `cv::resize` with INTER_AREA of the region cut with `cv::copyMakeBorder`'s BORDER_REPLICATE
  /// (each pixel outside the image repeats the nearest edge pixel). The border is never made:
  /// the region's rows and columns are read at their clamped image coordinates, so a row the
  /// border repeats is summed along x once. False and nothing written when !Handles(width,
  /// height, dst_width, dst_height) or the region does not overlap the image.
  bool ResizeRegion(const std::uint8_t* image, int image_width, int image_height, std::size_t step,
                    int x, int y, int width, int height, std::uint8_t* dst, int dst_width,
                    int dst_height, std::size_t dst_step);

 private:
  /// One axis: destination index d reads source index[d · taps + k] with weight[d · taps + k],
  /// k < taps, in ascending source order; taps past a pixel's own are weight 0 on its last one.
  struct Axis {
    int taps = 0;
    std::vector<int> index;
    std::vector<float> weight;
  };
  static void Table(int src_size, int dst_size, Axis* axis);

  Axis x_, y_;
  std::vector<int> columns_;  ///< x_.index as columns of the part of a row that is read
  int table_src_w_ = -1, table_src_h_ = -1, table_dst_w_ = -1, table_dst_h_ = -1;
  std::vector<float> rows_;  ///< every image row read, summed along x: [row][dst_width · 3]
  std::vector<float> row_;   ///< one source row as float
};

}  // namespace pptrack
