#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace pptrack {

/// @brief Pinhole intrinsics [px]; default a Kinect-class 640×480 sensor.
struct CameraIntrinsics {
  float fx = 525.0f;  ///< focal length x [px]
  float fy = 525.0f;  ///< focal length y [px]
  float cx = 319.5f;  ///< principal point x [px]
  float cy = 239.5f;  ///< principal point y [px]
  int width = 640;    ///< image width [px]
  int height = 480;   ///< image height [px]

  bool IsValid(std::string* error) const;
  /// @brief Pixel (u, v) of camera-frame point p (p.z > 0).
  Eigen::Vector2f Project(const Eigen::Vector3f& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
};

/// @brief An 8-bit RGB image, row-major, 3 bytes a pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width·height·3 bytes

  bool empty() const { return width <= 0 || height <= 0; }
  const std::uint8_t* At(int u, int v) const { return &rgb[3 * (std::size_t(v) * width + u)]; }
};

/// @brief An axis-aligned image box [px]; x, y is the top-left corner.
struct ImageBox {
  float x = 0, y = 0, width = 0, height = 0;
  float cx() const { return x + width / 2; }  ///< centre [px]
  float cy() const { return y + height / 2; }
  /// @brief No box: a frame where the annotated target is not visible (a NaN row).
  bool empty() const { return !(width > 0 && height > 0); }
};

}  // namespace pptrack
