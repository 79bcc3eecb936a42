#pragma once
/// @file The pptrack_ros node's settings from the ROS parameter server (issue 20): the same
/// names as `pptrack track`'s flags and config file (pipeline/settings.hpp), read by the same
/// parsers. Includes roscpp: only the node's code includes it.
#include <ros/node_handle.h>

#include <set>
#include <string>

#include "pipeline/settings.hpp"

namespace pptrack {

/// @brief Settings from the private parameters of `pnh`: first `~config` (a YAML file as
/// `track --config` reads it: its settings; keys of its own, such as input, are left), then
/// every parameter that names a setting, which wins: its key with '_' for '-' (ROS names have no
/// '-'), at the top level or in its section (~voxel_size or ~voxel/voxel_size). The names in
/// `own` are the node's own parameters and skipped. False + *error naming the parameter for a
/// name that is no setting or a value a setting cannot take.
bool SettingsFromRosParams(const ros::NodeHandle& pnh, const std::set<std::string>& own,
                           Settings* settings, std::string* error);

/// @brief An error of the settings (Settings::Resolve names them as `pptrack track`'s flags)
/// in the node's terms: each --flag-name as the private parameter ~flag_name.
std::string InRosParamTerms(const std::string& error);

}  // namespace pptrack
