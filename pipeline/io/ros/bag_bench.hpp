#pragma once
/// @file How fast `bag:` reads a bag, beside ROS's own way (`pptrack bench bag`).
#include <string>

namespace pptrack {

/// @brief Per-frame read times of one bag topic [ms], medians over every frame of every repeat.
struct BagReadFigures {
  std::string topic;
  std::size_t frames = 0;
  double pptrack_ms = 0;  ///< `bag:` (OpenBag + Next): message, checks, cloud and colour image
  /// rosbag::View + MessageInstance::instantiate + pcl::fromROSMsg into pcl::PointXYZRGBA, the
  /// cloud alone; only for PointCloud2 topics and when pcl_conversions was found (else < 0).
  double peer_ms = -1;
  double pptrack_cloud_ms = 0;  ///< `bag:`'s time without the colour image (ImageFromCloud)
};

/// @brief Reads `spec` (bag:FILE[?topic=...]) `repeats` times with both readers, alternating;
/// false + *error when it cannot be read.
bool MeasureBagRead(const std::string& spec, int repeats, BagReadFigures* figures,
                    std::string* error);

}  // namespace pptrack
