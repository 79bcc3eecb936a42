#pragma once
/// @file Body-pose recognition in thermal images (thermal-tracking.txt §3.2): the silhouette by
/// thresholding, the Hu invariant moments of its contour (Eqs. 21–23), and the Mahalanobis
/// distance to each trained pose class (Eq. 24) with a rejection threshold.
#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "people/camera.hpp"

namespace pptrack {

/// The 7 Hu moments of a silhouette, each as sign(h)·|h|^(1/p), p its degree in the normalised
/// central moments: the raw moments span 20 orders of magnitude (h1 ~ 0.4, h7 ~ 1e-8), which no
/// covariance estimate survives; the root keeps their order and sign, and unlike a log it is
/// continuous through 0, where the h5 and h7 of a symmetric pose (Y, T) sit with random signs.
using HuFeature = std::array<double, 7>;

/// @brief The silhouette of the warm body in `grey` (8-bit) inside `roi` (the whole frame when
/// empty): Otsu's threshold over the region, the largest outer contour. Empty when none, or
/// when the region spans fewer than 16 grey levels (no body against a background).
std::vector<cv::Point> ExtractSilhouette(const cv::Mat& grey, const ImageBox& roi = {});

/// @brief Hu moments of a contour (cv::moments of the polygon, cv::HuMoments), log-scaled.
/// False when the contour encloses no area.
bool ComputeHuFeature(const std::vector<cv::Point>& contour, HuFeature* feature);

/// @brief One trained pose: the mean m and inverse covariance K⁻¹ of its training features.
struct PoseClass {
  std::string name;
  HuFeature mean{};
  cv::Matx<double, 7, 7> inv_cov = cv::Matx<double, 7, 7>::eye();
  int samples = 0;
};

/// @brief A pose's match: its name and Mahalanobis distance (Eq. 24, the squared form).
struct PoseMatch {
  std::string name;  ///< "" when rejected (best distance above the threshold) or untrained
  double distance = 0;
  std::vector<double> distances;  ///< to each class, in the model's order
};

/// @brief The pose classes and the rejection threshold.
class PoseModel {
 public:
  /// @brief Learns one class per label from its features. Each class needs at least 8 samples
  /// (7 dimensions: an invertible covariance); false + *error otherwise. The covariance gets a
  /// ridge of 1 % of its mean variance: 25 samples of 7 moments give near-singular estimates whose
  /// thin directions put single test silhouettes of the true pose far from their class
  /// (docs/BENCHMARKS.md).
  bool Train(const std::vector<std::string>& labels, const std::vector<HuFeature>& features,
             std::string* error);
  /// @brief Eq. (24) to each class; the nearest one unless its distance exceeds reject_distance.
  PoseMatch Classify(const HuFeature& feature) const;
  const std::vector<PoseClass>& classes() const { return classes_; }
  /// Above this squared Mahalanobis distance a silhouette is no known pose. Default 24.3, the
  /// 99.9 % point of χ² with 7 degrees of freedom (what a class's own members stay under if its
  /// features were Gaussian). Measured on generated silhouettes (trained on 5 builds × 5
  /// repetitions per pose, tested on 200 new ones per pose): 95.5 % of "Y", 99.5 % of "T",
  /// 100 % of "left arm raised" accepted, none named wrong; 91.5 % of arms-down people rejected.
  double reject_distance = 24.3;
  /// @brief YAML or JSON through cv::FileStorage (format version 1); false + *error.
  bool Save(const std::string& path, std::string* error) const;
  bool Load(const std::string& path, std::string* error);

 private:
  std::vector<PoseClass> classes_;
};

}  // namespace pptrack
