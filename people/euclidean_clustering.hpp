#pragma once
#include <string>
#include <vector>

#include "filters/cloud.hpp"

namespace pptrack {

/// @brief Settings of Euclidean clustering of the points above the ground.
struct ClusterConfig {
  float tolerance_m = 0.12f;  ///< points closer than this join one cluster [m]; default 2 × voxel
  int min_points = 36;        ///< smaller clusters are dropped; default PCL app's 1.3·0.1/0.06²
  int max_points = 5111;      ///< larger clusters are dropped; default PCL app's 2.3·8/0.06²

  bool IsValid(std::string* error) const;
};

/// @brief Connected components of `cloud[indices]` under "distance < tolerance" — the clusters
/// `pcl::EuclideanClusterExtraction` finds — using a hashed grid of tolerance-sized cells instead
/// of a k-d tree. Clusters hold indices into `cloud`, sorted ascending; the list is sorted by size,
/// largest first, as PCL's.
std::vector<std::vector<int>> EuclideanClusters(const Cloud& cloud, const std::vector<int>& indices,
                                                const ClusterConfig& config);

}  // namespace pptrack
