#pragma once
/// @file `track --bag-out FILE.bag` (issue 20): a run's results as the pptrack_ros node publishes
/// them, into a ROS 1 bag, to replay in RViz beside the run's input. ROS-free header.
#include <memory>
#include <string>

#include "pipeline/run.hpp"

namespace pptrack {

class Navigator;

/// @brief A sink writing each frame's ResultMessages (result_messages.hpp) under /pptrack
/// (/pptrack/people, markers, target, map) and the command on /cmd_vel, stamped (header and bag
/// time) with the frame's stamp, in `world_frame`; `navigator` (may be null) gives the map.
/// nullptr + *error when `path` cannot be written (or pptrack was built without ROS). The bag
/// is closed (its index written) by Finish; a run that ends early keeps every frame written
/// before, since the destructor closes it too.
std::unique_ptr<RunSink> OpenResultBag(const std::string& path, Navigator* navigator,
                                       const std::string& world_frame, std::string* error);

}  // namespace pptrack
