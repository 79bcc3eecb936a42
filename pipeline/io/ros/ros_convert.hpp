#pragma once
/// @file ROS 1 messages ↔ pptrack's types, for everything that reads them: a bag (`bag:`) and the
/// pptrack_ros node's topics. ROS code only.
#include <geometry_msgs/Transform.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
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

/// Depth images pptrack reads: 16UC1 and mono16 in mm, 32FC1 in m.
bool IsDepthEncoding(const std::string& encoding);
/// Colour images pptrack reads beside a depth image: rgb8, bgr8.
bool IsColourEncoding(const std::string& encoding);

/// @brief What makes an image message unusable at `bytes_per_pixel` ("" when nothing does): a
/// big-endian multi-byte image, no pixels, rows shorter than a row of pixels, data shorter
/// than its rows.
std::string ImageProblem(const sensor_msgs::Image& m, int bytes_per_pixel);

/// @brief The intrinsics of a CameraInfo: fx, fy, cx, cy from its matrix K and its size. False
/// + *why when K has no positive focal lengths or the size is zero.
bool IntrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& m, CameraIntrinsics* k,
                              std::string* why);

/// @brief The frame of a depth image (IsDepthEncoding) of the camera `k` (its size), coloured
/// by `colour` when given (rgb8 / bgr8 registered to it, of its size; checked by the caller):
/// the organized cloud back-projected through `k` (DepthImageToCloud), its image, stamped with
/// the header's stamp (0 left as 0). False + *error (naming `name`) for another encoding, a
/// broken image (ImageProblem), a size that is not the camera's, or no depth at any pixel.
bool FrameFromDepthImage(const sensor_msgs::Image& depth, const sensor_msgs::Image* colour,
                         const CameraIntrinsics& k, const std::string& name, Frame* frame,
                         std::string* error);

/// @brief A frame id as tf2 keeps it: without a leading '/'.
std::string FrameId(const std::string& id);

Eigen::Isometry3d FromRos(const geometry_msgs::Transform& t);
geometry_msgs::Transform ToRos(const Eigen::Isometry3d& T);

}  // namespace pptrack
