#pragma once
/// @file Point and cloud types shared by every pptrack stage.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pptrack {

/// @brief The point type of every frame: what PCL's OpenNI2 grabber produces (camera frame, [m]).
using PointT = pcl::PointXYZRGBA;
/// @brief A cloud in the camera frame: x right, y down, z forward (optical axis) [m].
using Cloud = pcl::PointCloud<PointT>;

}  // namespace pptrack
