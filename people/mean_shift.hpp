#pragma once
/// @file Mean-shift tracking on a multi-feature (grey level + edge bit) histogram: the thermal
/// branch's tracker (thermal-tracking.txt §2.4.1, §3.3–§3.4).
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "people/camera.hpp"

namespace pptrack {

/// @brief Settings of the multi-feature histogram and the mean-shift search.
struct MeanShiftConfig {
  int grey_bits = 4;  ///< M: grey levels quantised to 2^M bins (docs/BENCHMARKS.md)
  /// The edge bit (Eqs. 25–27): set where the Sobel gradient magnitude exceeds edge_threshold,
  /// giving 2^(M+1) bins. Off: the traditional single-feature (grey only) tracker, same code.
  bool edge_feature = true;
  /// Th on |∇I| of 3×3 Sobel on 8-bit grey: low enough for the bands of a jacket, high enough
  /// that blur fringes and noise do not set the bit (docs/BENCHMARKS.md).
  float edge_threshold = 60.0f;
  float min_shift_px = 0.5f;  ///< iterations stop when the centre moves less [px]
  int max_iterations = 20;    ///< per scale and frame
  /// Sizes tried around the last one each frame (Comaniciu et al.: ±10 %); the best is kept.
  std::vector<float> scales{0.9f, 1.0f, 1.1f};
  /// New size = γ · best + (1 − γ) · last (Comaniciu et al.'s γ = 0.1 damps the bias of the
  /// Bhattacharyya coefficient towards smaller windows); 1 = the best size as it is.
  float scale_gamma = 0.1f;
  float lost_distance = 0.6f;  ///< d(y) (Eq. 30) above this flags the target lost
  /// Start each frame's search where the last frame's motion leads (constant velocity) instead
  /// of at the last position. Mean shift stops short of the maximum by a few pixels (the stop
  /// rule of 0.5 px meets the shrinking steps of a uniformly warm target first), so a walking
  /// person is otherwise trailed by 2–5 px; false: the thesis's tracker as it is.
  bool predict_motion = true;
  /// The target's ellipse is also cut into this many horizontal bands (head, body, legs), each
  /// with its own histogram; 1: one histogram, the thesis's model. A person's parts keep their
  /// order, so a box sliding down onto the warm legs or across to a person dressed otherwise
  /// loses likeness the one histogram does not see (docs/BENCHMARKS.md, thermal).
  int parts = 4;
  /// λ: ρ = (1 − λ) ρ_whole + λ Σ_j m_j ρ_j (m_j the band's share of the kernel), with parts > 1.
  float parts_weight = 0.5f;
  /// Further starts of the search, this many box widths left and right of the predicted centre
  /// at the last size: each is scored where it starts and the search runs from the best one.
  /// Mean shift climbs only to the nearest maximum of ρ: after a person walks past in front,
  /// the target can stand a box width away. Empty: the one start of the thesis.
  std::vector<float> side_starts{0.75f, 1.5f};
  /// Every k-th row and column of a candidate's ellipse (k the smallest that leaves at most
  /// this many pixels; the model takes every pixel); 0: every pixel. A person 200 px tall holds
  /// 8000: a quarter of them gives the same histogram within its noise for a quarter the time.
  int max_samples = 2500;
  /// @brief The thesis's tracker (thermal-tracking.txt §3.4): one histogram, one start (at each
  /// of the scales), every pixel.
  static MeanShiftConfig Thesis();
  /// @brief This config with the thesis's model and search (parts, side starts, sampling), its
  /// features (grey bits, edge bit and threshold) and loss test kept.
  MeanShiftConfig WithThesisModel() const;
  bool IsValid(std::string* error) const;
};

/// @brief One frame of tracking.
struct MeanShiftResult {
  ImageBox box;         ///< where the target is now
  double rho = 0;       ///< Bhattacharyya coefficient with the model, Eq. (29)
  double distance = 1;  ///< d(y) = sqrt(1 − ρ), Eq. (30)
  int iterations = 0;   ///< mean-shift steps at the chosen scale
  bool lost = false;    ///< distance > lost_distance
};

/// @brief Each pixel's histogram bin b(x): its grey level's top M bits, plus 2^M where the edge
/// bit is set (Eq. 27: the MSB of an M+1-bit feature). `grey` is 8-bit, one channel; CV_16U out.
cv::Mat FeatureImage(const cv::Mat& grey, const MeanShiftConfig& config);

/// @brief FeatureImage's bins computed on demand, a tile at a time: each bin equals FeatureImage's
/// on the whole frame (Sobel on a tile reads the frame's pixels around it), but a tracker that
/// looks at a few boxes pays only for the tiles they touch. The buffers are kept from frame to
/// frame (fresh ones cost their pages' first touch: 0.7 ms for a 640 × 480 frame's three). A copy
/// starts without a frame (buffers are never shared).
class LazyFeatureImage {
 public:
  static constexpr int kTileWidth = 64, kTileHeight = 32;
  LazyFeatureImage() = default;
  LazyFeatureImage(const LazyFeatureImage& other);
  LazyFeatureImage& operator=(const LazyFeatureImage& other);
  LazyFeatureImage(LazyFeatureImage&&) = default;
  LazyFeatureImage& operator=(LazyFeatureImage&&) = default;
  /// @brief A new frame (8-bit grey, kept by reference until the next Reset): no tile computed.
  void Reset(const cv::Mat& grey, const MeanShiftConfig& config);
  /// @brief The frame's feature image, its bins valid at least over `region` (clipped to it).
  const cv::Mat& Ensure(const cv::Rect& region);
  /// @brief Tiles computed since Reset.
  int computed_tiles() const { return computed_; }

 private:
  cv::Mat grey_, features_, dx_, dy_;
  MeanShiftConfig config_;
  std::vector<std::uint8_t> done_;
  int tiles_x_ = 0, tiles_y_ = 0, computed_ = 0;
};

/// @brief The kernel-weighted histogram of the ellipse inscribed in `box` (Eqs. 9–10 / 12–13):
/// Epanechnikov profile k(r²) = 1 − r², normalised to sum 1; all zero when the ellipse holds no
/// pixel of the image.
std::vector<float> EllipseHistogram(const cv::Mat& features, const ImageBox& box, int bins);

/// @brief The tracking error of Eq. (31): the distance between (centre x, centre y, height,
/// width) of the truth and of the estimate [px].
double BoxError(const ImageBox& truth, const ImageBox& estimate);

/// @brief Bhattacharyya coefficient of two histograms of one size, Eq. (29).
double Bhattacharyya(const std::vector<float>& p, const std::vector<float>& q);

/// @brief The mean-shift tracker of Comaniciu et al. on the multi-feature histogram: the model
/// of the first box (Eq. 9), in each frame mean-shift iterations with the weights of Eq. (17)
/// from the last position at each of the scales, the best ρ kept. By default the model is also
/// one histogram per horizontal band and the search also starts beside the target
/// (MeanShiftConfig::parts, side_starts); MeanShiftConfig::Thesis() is the thesis's tracker.
class MeanShiftTracker {
 public:
  explicit MeanShiftTracker(const MeanShiftConfig& config) : config_(config) {}
  /// @brief Takes the target model from `box` in `grey` (8-bit). False + *error when the box is
  /// empty, not finite, or not inside the image.
  bool Init(const cv::Mat& grey, const ImageBox& box, std::string* error);
  /// @brief The target in the next frame (8-bit grey, the size of the first).
  MeanShiftResult Track(const cv::Mat& grey);
  /// @brief ρ of the model with `box` in `grey` (the likeness Track maximises).
  double Likeness(const cv::Mat& grey, const ImageBox& box) const;
  int bins() const { return (config_.edge_feature ? 2 : 1) << config_.grey_bits; }
  /// The target model: the whole ellipse's histogram (bins() entries), then each band's.
  const std::vector<float>& model() const { return model_; }

 private:
  /// Mean shift at one size from `start`; returns the converged box and its ρ.
  MeanShiftResult Search(LazyFeatureImage* features, ImageBox start) const;
  /// The histograms of `box` (the whole ellipse's, then each band's) and ρ against the model.
  double Rho(const cv::Mat& features, const ImageBox& box, int step,
             std::vector<float>* histograms) const;
  /// The row and column step of the samples in a candidate's ellipse (max_samples).
  int SampleStep(const ImageBox& box) const;
  MeanShiftConfig config_;
  std::vector<float> model_;
  ImageBox box_;
  float vx_ = 0, vy_ = 0;  // the last frame's motion of the centre [px / frame]
  cv::Size size_;
  LazyFeatureImage features_;  // this frame's bins, where the search has looked
};

/// @brief OpenCV's trackers on the same feature bins, for comparison: the model is the plain
/// histogram of the first box (cv::calcHist, scaled to 0–255, as OpenCV's camshift sample does),
/// each frame is back-projected (cv::calcBackProject), masked to warm pixels (above the
/// frame's mean + 1 s.d., as the sample masks by colour range), and cv::meanShift (fixed window) or
/// cv::CamShift (window adapted to the blob's moments) run on it with the same stop rule
/// (0.5 px or 20 iterations).
class OpenCvHistogramTracker {
 public:
  enum class Method { kMeanShift, kCamShift };
  OpenCvHistogramTracker(const MeanShiftConfig& config, Method method)
      : config_(config), method_(method) {}
  bool Init(const cv::Mat& grey, const ImageBox& box, std::string* error);
  ImageBox Track(const cv::Mat& grey);

 private:
  MeanShiftConfig config_;
  Method method_;
  cv::Mat hist_;
  cv::Rect window_;
};

}  // namespace pptrack
