#pragma once
/// @file ROS 1 messages ↔ pptrack's types, for everything that reads them: a bag (`bag:`) and the
/// pptrack_ros node's topics. ROS code only.
#include <geometry_msgs/Transform.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <string>

#include "pipeline/frame.hpp"

namespace pptrack {

/// @brief The frame of a PointCloud2 (its data taken): organized or not, float32 x y z and colour
/// from rgb / rgba, checked as a PCD body is (FrameFromCloudBlob: `name` in its errors), stamped
/// with the header's stamp (0 left as 0). False + *error for a big-endian or broken message.
bool FrameFromPointCloud2(sensor_msgs::PointCloud2& m, const std::string& name,
                          const CameraIntrinsics& k, Frame* frame, std::string* error);

/// @brief A frame id as tf2 keeps it: without a leading '/'.
std::string FrameId(const std::string& id);

Eigen::Isometry3d FromRos(const geometry_msgs::Transform& t);
geometry_msgs::Transform ToRos(const Eigen::Isometry3d& T);

}  // namespace pptrack
