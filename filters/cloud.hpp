#pragma once
/// @file Point and cloud types shared by every pptrack stage.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>

namespace pptrack {

/// @brief The point type of every frame: what PCL's OpenNI2 grabber produces (camera frame, [m]).
using PointT = pcl::PointXYZRGBA;
/// @brief A cloud in the camera frame: x right, y down, z forward (optical axis) [m].
using Cloud = pcl::PointCloud<PointT>;
/// @brief Floats from one point's field to the next one's in a cloud: the stride of, say, the z of
/// an organized cloud read in place as a depth image.
constexpr std::size_t kPointStrideFloats = sizeof(PointT) / sizeof(float);
static_assert(sizeof(PointT) % sizeof(float) == 0);

/// @brief floor(v) as an int32 for |v| < 2^31: truncation, minus one when that rounded up. Equal to
/// `std::int32_t(std::floor(v))` there, and about twice as fast without SSE4.1's `roundss`
/// (the voxel grid and the clustering take it three times per point).
inline std::int32_t FloorToInt(float v) {
  const auto t = static_cast<std::int32_t>(v);
  return t - std::int32_t(v < static_cast<float>(t));
}

}  // namespace pptrack
