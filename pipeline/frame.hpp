#pragma once
#include <Eigen/Geometry>
#include <chrono>
#include <optional>
#include <string>

#include "filters/cloud.hpp"
#include "people/camera.hpp"

namespace pptrack {

/// @brief One RGB-D frame as every stage sees it.
struct Frame {
  Cloud::Ptr cloud;        ///< camera frame [m]; organized (width × height) when the sensor is
  bool has_color = false;  ///< false for XYZ-only clouds: no colour, no HOG
  RgbImage image;          ///< the colour image (organized: its pixels; else projected)
  CameraIntrinsics intrinsics;  ///< of `image`
  double stamp_s = 0.0;         ///< [s]; grabber time from the file name, else index / fps
  std::optional<Eigen::Isometry3f> T_world_camera;  ///< pose when known
  std::string name;                                 ///< where it came from (file path)
  int index = 0;                                    ///< position in its sequence
  /// When a live source (a sensor, `track --live`) received it: the frame's latency is the time
  /// from here to its result.
  std::optional<std::chrono::steady_clock::time_point> received;
};

/// @brief The colour image of a cloud: its pixels when organized, else its points projected with
/// `intrinsics` (nearest point wins) into an intrinsics.width × intrinsics.height image.
RgbImage ImageFromCloud(const Cloud& cloud, const CameraIntrinsics& intrinsics);

}  // namespace pptrack
