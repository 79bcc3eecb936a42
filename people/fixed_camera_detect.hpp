#pragma once
/// @file People seen by a fixed surveillance camera (cooperative-surveillance.txt §2.1–§2.2):
/// background subtraction (cv::BackgroundSubtractorMOG2, shadows removed), morphological
/// denoising and blobs within size limits; and OpenCV's HOG people detector for comparison.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "people/camera.hpp"

namespace cv {
class BackgroundSubtractorMOG2;
class HOGDescriptor;
}  // namespace cv

namespace pptrack {

struct BlobConfig {
  int history = 200;          ///< MOG2's history [frames]
  double var_threshold = 25;  ///< MOG2's Mahalanobis² threshold of a background match
  double learning_rate = -1;  ///< MOG2's rate per frame; −1: 1 / history (OpenCV's choice)
  int open_px = 3;            ///< opening: speckle smaller than this goes [px]; 0 = none
  int close_px = 9;           ///< closing: joins a body split by background-like clothing [px]
  /// Kept blobs: area between these fractions of the frame, height / width within the range.
  double min_area = 0.0008, max_area = 0.25;
  float min_aspect = 0.8f, max_aspect = 6.0f;
  bool IsValid(std::string* error) const;
};

/// @brief MOG2 background subtraction, shadows (marked 127 by MOG2) removed, opened and closed;
/// each frame's person-sized blobs. Feed frames in order, one camera per detector.
class BlobDetector {
 public:
  explicit BlobDetector(const BlobConfig& config);
  ~BlobDetector();
  /// @brief The blobs of the next frame (8-bit grey or BGR), largest first.
  std::vector<ImageBox> Apply(const cv::Mat& frame);
  /// @brief The last frame's foreground after denoising (255 = foreground).
  const cv::Mat& foreground() const { return foreground_; }

 private:
  BlobConfig config_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> mog2_;
  cv::Mat foreground_;
};

/// @brief OpenCV's HOG people detector (Dalal–Triggs, cv::HOGDescriptor's default linear SVM) on
/// the frame scaled by `scale`, boxes in the frame's pixels.
///
/// OpenCV's detectMultiScale only shrinks the image, so nobody shorter than its 64 × 128 window
/// (a person of about 100 px in it) is found. With `upscale` U > 1 the pyramid also goes up: the
/// frame enlarged U times is searched at the levels 1.05^-i that cover the scales [1, U), i.e.
/// windows of 128 / U to 128 px. The hits of both pyramids are grouped together as
/// detectMultiScale groups its own (HOGDescriptor::groupRectangles, 2 hits, eps 0.2), so U = 1
/// is exactly OpenCV's detector. The pyramid's area, and so its cost, grows about as U².
class HogPeopleDetector {
 public:
  explicit HogPeopleDetector(double scale = 1.0, double upscale = 1.0);
  ~HogPeopleDetector();
  std::vector<ImageBox> Detect(const cv::Mat& frame) const;
  /// @brief The shortest person (tight box) the pyramid reaches, in the frame's pixels.
  double MinPersonHeight() const;

 private:
  double scale_, upscale_;
  std::unique_ptr<cv::HOGDescriptor> hog_, hog_up_;
};

}  // namespace pptrack
