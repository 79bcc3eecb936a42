#pragma once
/// @file A depth image (and the colour image registered to it) as an organized cloud: what an
/// RGB-D camera's driver gives (OpenNI2, a ROS depth topic) turned into the cloud every stage
/// reads.
#include <cstddef>
#include <cstdint>

#include "filters/cloud.hpp"
#include "people/camera.hpp"

namespace pptrack {

/// @brief A depth image in memory: `width` × `height` samples, `step` bytes a row.
struct DepthImageView {
  enum class Type {
    kU16,  ///< unsigned 16-bit, `scale` metres a unit (1 mm: 0.001); 0 = no sample
    kF32,  ///< float metres; 0, NaN and ±inf = no sample
  };
  const std::uint8_t* data = nullptr;
  std::size_t step = 0;
  int width = 0, height = 0;
  Type type = Type::kU16;
  float scale = 0.001f;
};

/// @brief An 8-bit 3-channel colour image of the depth image's size, registered to it.
struct ColourImageView {
  const std::uint8_t* data = nullptr;  ///< nullptr: no colour
  std::size_t step = 0;
  bool bgr = false;  ///< channel order B, G, R (OpenCV, ROS `bgr8`); else R, G, B
};

/// @brief The organized cloud of `depth` through `k` (whose size is the image's), made as PCL's
/// OpenNI2Grabber::convertToXYZRGBPointCloud makes it: z = d · scale, x = (u − cx) z / fx,
/// y = (v − cy) z / fy (with 1/fx, 1/fy multiplied, as PCL does), NaN without a sample; colour
/// from `colour` when given, alpha 255.
Cloud::Ptr DepthImageToCloud(const DepthImageView& depth, const ColourImageView& colour,
                             const CameraIntrinsics& k);

}  // namespace pptrack
