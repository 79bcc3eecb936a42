#pragma once
/// @file The pptrack_ros node's input (issue 20): frames from a live sensor_msgs/PointCloud2
/// topic (as openni2_launch and realsense2_camera publish it), posed from /tf. Includes roscpp:
/// only the node's code includes it.
#include <ros/node_handle.h>

#include <memory>
#include <string>

#include "pipeline/source.hpp"

namespace pptrack {

struct TopicSourceOptions {
  std::string cloud_topic = "/camera/depth_registered/points";
  /// The world frame of the tracking: each cloud's pose is the transform from its frame_id up
  /// to this one in /tf and /tf_static at the cloud's stamp. Empty, or no /tf leading there by
  /// the first cloud (within tf_wait_s): clouds without a pose for the whole run (the floor
  /// frame under the camera).
  std::string world_frame = "odom";
  /// How long a cloud waits for /tf to reach its stamp (tf comes after the cloud) [s]; a cloud
  /// still without its transform then is that frame's error.
  double tf_wait_s = 0.3;
  CameraIntrinsics intrinsics;  ///< for unorganized clouds
};

/// @brief Subscribes (on `nh`, served by the caller's spinner) to the cloud topic, /tf and
/// /tf_static. Each cloud is made into a frame on arrival (`received` then) into a newest-wins
/// queue of one: a pipeline slower than the sensor works on the newest cloud and the others are
/// counted as dropped. Next waits for a frame and ends (kEnd) once ros::ok() is false. A cloud
/// that cannot be read (a big-endian one, broken fields) is that frame's error.
std::unique_ptr<FrameSource> OpenTopicSource(ros::NodeHandle& nh,
                                             const TopicSourceOptions& options);

}  // namespace pptrack
