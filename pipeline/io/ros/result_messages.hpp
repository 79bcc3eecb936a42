#pragma once
/// @file The ROS messages of one frame of a tracking run (issue 20), made in one place for
/// everything that sends them: `track --bag-out` writes them into a bag, the pptrack_ros node
/// publishes them. Includes ROS message headers: only ROS code includes it.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>

#include "pipeline/run.hpp"

namespace pptrack {

class Navigator;

/// @brief The topics, relative to the node's namespace (`track --bag-out` puts them under
/// /pptrack, the node's default name); `cmd_vel` is the velocity command a base listens to.
struct ResultTopics {
  static constexpr const char* kPeople = "people";
  static constexpr const char* kMarkers = "markers";
  static constexpr const char* kTarget = "target";
  static constexpr const char* kMap = "map";
  static constexpr const char* kCmdVel = "cmd_vel";
};

/// @brief One frame's results in the world frame (the tracking's: z up, the floor at z = 0).
struct ResultMessages {
  /// The confirmed and occluded tracks (as tracks_mot.csv holds them): on the floor, facing
  /// their velocity (their ids are the boxes' marker ids).
  geometry_msgs::PoseArray people;
  /// A DELETEALL, then per person a box (1.7 m, the target red, the occluded grey, the others
  /// green) and its id as text above it; the search points while the target is lost.
  visualization_msgs::MarkerArray markers;
  /// The target's pose, while a target is chosen and tracked (confirmed or occluded).
  std::optional<geometry_msgs::PoseStamped> target;
  /// The floor grid (-1 unknown, 0 free, 100 occupied), with a navigator, in a frame whose map
  /// changed.
  std::optional<nav_msgs::OccupancyGrid> map;
  /// The navigator's velocity command (v forward, w counter-clockwise), with a navigator.
  std::optional<geometry_msgs::Twist> cmd_vel;
};

/// @brief ROS time of a frame stamp [s]; ROS reads 0 as "no stamp", so 0 becomes 1 ns.
ros::Time RosStamp(double stamp_s);

/// @brief The messages of `frame` (a record RunTracking gave its sinks), stamped with the frame's
/// stamp, in `world_frame`; `navigator` (may be null) gives the floor grid.
ResultMessages MakeResultMessages(const RunFrame& frame, Navigator* navigator,
                                  const std::string& world_frame);

}  // namespace pptrack
