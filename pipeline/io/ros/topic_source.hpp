#pragma once
/// @file The pptrack_ros node's input (issue 20): frames from a live sensor_msgs/PointCloud2
/// topic (as openni2_launch and realsense2_camera publish it), or from a depth image topic with
/// its camera_info and a colour image, posed from /tf. Includes roscpp:
/// only the node's code includes it.
#include <ros/node_handle.h>

#include <memory>
#include <string>

#include "pipeline/source.hpp"

namespace pptrack {

struct TopicSourceOptions {
  std::string cloud_topic = "/camera/depth_registered/points";
  /// Depth images instead of clouds (openni2_launch's /camera/depth_registered/image_raw): 16UC1
  /// or mono16 in mm, 32FC1 in m, back-projected through the newest CameraInfo of
  /// camera_info_topic. Empty: clouds from cloud_topic.
  std::string depth_topic;
  /// The depth images' CameraInfo; empty: the one beside depth_topic (…/camera_info). Depth
  /// images that come before the first one are dropped (counted), with a warning.
  std::string camera_info_topic;
  /// The colour image registered to the depth image (rgb8 / bgr8, of its size), paired with each
  /// depth image by header stamp (within 20 ms, as TUM's associate.py). Empty: no colour. With
  /// it, a depth image whose colour image does not come before the next depth image is dropped
  /// (counted), as message_filters' synchronizers drop it.
  std::string color_topic;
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

/// @brief Subscribes (on `nh`, served by the caller's spinner) to the cloud topic (or the depth,
/// camera_info and colour topics), /tf and /tf_static. Each cloud (depth image) is made into a
/// frame on arrival (`received` then) into a newest-wins
/// queue of one: a pipeline slower than the sensor works on the newest cloud and the others are
/// counted as dropped. Next waits for a frame and ends (kEnd) once ros::ok() is false. A cloud
/// or an image that cannot be read (a big-endian one, broken fields, another encoding or size, a
/// camera_info without a camera matrix) is that frame's error.
/// @brief What a source of these options reads, in words: the cloud topic, or the depth topic
/// "(camera_info T, colour T)".
std::string TopicSourceInput(const TopicSourceOptions& options);

std::unique_ptr<FrameSource> OpenTopicSource(ros::NodeHandle& nh,
                                             const TopicSourceOptions& options);

}  // namespace pptrack
