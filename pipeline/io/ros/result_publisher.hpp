#pragma once
/// @file The pptrack_ros node's output (issue 20): each frame's ResultMessages published as
/// `track --bag-out` writes them. Includes roscpp: only the node's code includes it.
#include <ros/node_handle.h>

#include <memory>
#include <string>

#include "pipeline/run.hpp"

namespace pptrack {

class Navigator;

/// The frame of the results of frames that have no pose (no /tf to the world frame): the
/// tracking's world is then the floor under the camera at the first frame.
inline constexpr const char* kFloorFrame = "pptrack_floor";

/// @brief A sink publishing people, markers, target and map on `pnh` (the node's private
/// namespace: ~people, ~markers, ~target, ~map, the map latched) and, when `drive`, the command
/// on `nh`'s cmd_vel; in `world_frame`, or in kFloorFrame for a frame without a pose.
/// `navigator` (may be null) gives the map.
std::unique_ptr<RunSink> MakeResultPublisher(ros::NodeHandle& nh, ros::NodeHandle& pnh,
                                             Navigator* navigator, const std::string& world_frame,
                                             bool drive);

}  // namespace pptrack
