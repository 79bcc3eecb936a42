#pragma once
/// @file The one interface of the image-space branches (the thermal camera, the fixed
/// surveillance cameras): time-stamped images in, 2-D detections and tracks out, with floor-map
/// positions when the camera's image ↔ map homography is known. The pipeline's outputs and
/// evaluation (boxes, Eq. 31 errors, precision / recall at IoU ≥ 0.5) treat every branch alike.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "people/camera.hpp"

namespace pptrack {

/// @brief pptrack's RGB image as OpenCV's BGR (a copy, by cv::cvtColor on the image's bytes).
cv::Mat BgrFromRgb(const RgbImage& image);
/// @brief OpenCV's 8-bit BGR as pptrack's RGB image.
RgbImage RgbFromBgr(const cv::Mat& bgr);

/// @brief One frame of an image-space sensor.
struct ImageFrame {
  double stamp = 0;  ///< [s]
  cv::Mat image;     ///< 8-bit, one channel (thermal grey) or three (BGR)
};

/// @brief A person found in one frame.
struct ImageDetection {
  ImageBox box;
  double score = 1;                    ///< detector-specific confidence
  std::string label = "person";        ///< or what identifies it (a pose's name, "intruder", ...)
  std::optional<Eigen::Vector2f> map;  ///< floor contact point on the map [m], when calibrated
};

/// @brief A person followed over frames.
struct ImageTrack {
  int id = 0;
  ImageBox box;
  double distance = 0;  ///< appearance distance to the track's model (e.g. d(y), Eq. 30)
  bool lost = false;
  std::optional<Eigen::Vector2f> map;
};

/// @brief What a plugin makes of one frame.
struct ImageResult {
  double stamp = 0;
  std::vector<ImageDetection> detections;
  std::vector<ImageTrack> tracks;
  std::string state;  ///< the plugin's own phase, for a person to read ("searching", ...)
};

/// @brief Image → floor map: a plane homography H (map point ~ H · image point), fitted from at
/// least 4 image ↔ map pairs. A box's floor contact point is its bottom centre.
class FloorHomography {
 public:
  FloorHomography() = default;
  explicit FloorHomography(const cv::Matx33d& h) : h_(h) {}
  /// @brief Fits H by cv::findHomography (least squares over all pairs). False + *error for
  /// fewer than 4 pairs, unequal counts, non-finite points, 3 or more of them collinear in the
  /// image or on the map when there are only 4, or a degenerate result.
  static bool Fit(const std::vector<cv::Point2f>& image, const std::vector<cv::Point2f>& map,
                  FloorHomography* out, std::string* error);
  Eigen::Vector2f ToMap(const cv::Point2f& image) const;
  Eigen::Vector2f ContactPoint(const ImageBox& box) const {
    return ToMap({box.cx(), box.y + box.height});
  }
  const cv::Matx33d& matrix() const { return h_; }

 private:
  cv::Matx33d h_ = cv::Matx33d::eye();
};

/// @brief An image-space branch.
class ImagePlugin {
 public:
  virtual ~ImagePlugin() = default;
  virtual std::string name() const = 0;
  /// @brief One frame in, its detections and tracks out (map positions filled when calibrated).
  /// False + *error for a frame the plugin cannot use; its state is then unchanged.
  bool Process(const ImageFrame& frame, ImageResult* result, std::string* error);
  void set_calibration(std::optional<FloorHomography> h) { calibration_ = std::move(h); }
  const std::optional<FloorHomography>& calibration() const { return calibration_; }

 protected:
  virtual bool DoProcess(const ImageFrame& frame, ImageResult* result, std::string* error) = 0;

 private:
  std::optional<FloorHomography> calibration_;
};

}  // namespace pptrack
