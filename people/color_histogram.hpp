#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "people/camera.hpp"

namespace pptrack {

/// @brief A person's colour model: 8 hue × 4 saturation bins for coloured pixels (S ≥ 0.2 and
/// V ≥ 0.15) and 4 value bins for grey, white and black ones. Hue and saturation, not RGB, so that
/// a change of brightness (the `lighting` condition) moves few pixels between bins; greys get bins
/// of their own because their hue is noise. Normalised to sum 1 (or all zero when empty).
struct ColorHistogram {
  static constexpr int kHueBins = 8, kSatBins = 4, kGreyBins = 4;
  static constexpr int kBins = kHueBins * kSatBins + kGreyBins;
  std::array<float, kBins> bins{};
  float mass = 0;  ///< total kernel weight before normalisation (0: nothing was seen)

  /// @brief Bin of an RGB colour.
  static int BinOf(std::uint8_t r, std::uint8_t g, std::uint8_t b);
  /// @brief BinOf of each of `n` interleaved RGB pixels, into `bins`: the same float operations,
  /// without branches, so that the compiler vectorises them (tested on every colour).
  static void BinsOf(const std::uint8_t* rgb, int n, std::int32_t* bins);
  /// @brief this ← (1 − rate)·this + rate·other (slow adaptation of a track's model).
  void Blend(const ColorHistogram& other, float rate);
};

/// @brief How far [m] from a person's depth a pixel may lie and still count as theirs.
constexpr float kColorDepthToleranceM = 0.4f;

/// @brief Histogram of the pixels inside `box`, each weighted by the Epanechnikov kernel
/// k = 1 − r² over the ellipse inscribed in the box (Comaniciu et al. 2003). With `depth` (camera
/// z per pixel, row-major, NaN where none), only pixels within `depth_tolerance_m` of `person_z_m`
/// count, so the background between the legs and beside the arms stays out. The z of pixel i is
/// depth[i · depth_stride]: 1 for a depth image, sizeof(point) / sizeof(float) for the z field
/// of an organized point cloud, read in place.
ColorHistogram ComputeColorHistogram(const RgbImage& image, const ImageBox& box,
                                     const float* depth = nullptr, float person_z_m = 0.0f,
                                     float depth_tolerance_m = kColorDepthToleranceM,
                                     std::size_t depth_stride = 1);

/// @brief The same over the pixels whose `mask` (row-major, the image's size) is non-zero: a
/// segmented person's colour model without the background around it (cooperative-surveillance
/// Eq. 4, the hand-off's model of a fixed camera's blob).
ColorHistogram ComputeMaskedColorHistogram(const RgbImage& image, const ImageBox& box,
                                           const std::uint8_t* mask);

/// @brief Bhattacharyya coefficient ρ = Σ √(p_i q_i) (Eq. 16).
float BhattacharyyaCoefficient(const ColorHistogram& p, const ColorHistogram& q);
/// @brief Bhattacharyya distance d = √(1 − ρ) (Eq. 17).
float BhattacharyyaDistance(const ColorHistogram& p, const ColorHistogram& q);

}  // namespace pptrack
