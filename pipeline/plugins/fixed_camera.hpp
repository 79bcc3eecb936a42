#pragma once
/// @file The fixed-camera branch as an image-space plugin (cooperative-surveillance.txt §2):
/// blobs of background subtraction, their floor contact points on the map through each camera's
/// homography. Calibration files list each camera's image ↔ map point pairs.
#include <memory>
#include <string>
#include <vector>

#include "people/fixed_camera_detect.hpp"
#include "pipeline/image_plugin.hpp"

namespace pptrack {

/// @brief One camera of a calibration file: its name and image ↔ map pairs.
struct CameraCalibration {
  std::string name;
  std::vector<cv::Point2f> image;  ///< [px]
  std::vector<cv::Point2f> map;    ///< [m]
  FloorHomography homography;      ///< fitted from the pairs
};

/// @brief Reads a YAML calibration file:
///
///     cameras:
///       - name: corner
///         pairs:            # u, v (image px) -> x, y (map m), at least 4, no 3 on a line
///           - [120, 560, 0.0, 0.0]
///           - ...
///
/// and fits each camera's homography. False + *error naming the camera and the problem (no
/// cameras, a pair without 4 numbers, fewer than 4 pairs, collinear points, duplicate names).
bool ReadCalibration(const std::string& path, std::vector<CameraCalibration>* cameras,
                     std::string* error);

/// @brief One fixed camera: MOG2 blobs as detections ("person"), with map positions when
/// calibrated. Frames in order.
class FixedCameraPlugin : public ImagePlugin {
 public:
  explicit FixedCameraPlugin(const BlobConfig& config, std::string camera = "camera")
      : config_(config), camera_(std::move(camera)), blobs_(config) {}
  std::string name() const override { return "fixedcam " + camera_; }
  const cv::Mat& foreground() const { return blobs_.foreground(); }

 protected:
  bool DoProcess(const ImageFrame& frame, ImageResult* result, std::string* error) override;

 private:
  BlobConfig config_;
  std::string camera_;
  BlobDetector blobs_;
  bool checked_ = false;  // the config was found valid
};

}  // namespace pptrack
