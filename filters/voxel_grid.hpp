#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "filters/cloud.hpp"

namespace pptrack {

/// @brief Settings of the voxel-grid filter with its range crop along the optical axis.
struct VoxelGridConfig {
  float leaf_size_m = 0.06f;  ///< edge of a cubic voxel [m]; default 0.06 (PCL people app)
  float min_depth_m = 0.0f;   ///< points with z below this are dropped [m]; default 0
  float max_depth_m =
      5.0f;  ///< points with z above this are dropped [m]; default 5, inf = keep all

  /// @brief False, with the violated constraint in *error, when a field is out of range.
  bool IsValid(std::string* error) const;
};

/// @brief What the voxel grid kept and why the rest went.
struct VoxelGridResult {
  Cloud cloud;                      ///< one point per occupied voxel: centroid and mean colour
  std::size_t points_in = 0;        ///< points in the input
  std::size_t points_finite = 0;    ///< of those, with finite x, y, z
  std::size_t points_in_range = 0;  ///< of those, with min_depth_m <= z <= max_depth_m
  std::string error;                ///< non-empty when the grid could not be built (index overflow)
};

/// @brief Range crop then voxel-grid downsampling; the same voxels, centroids, colours and order as
/// `pcl::VoxelGrid` with `setFilterFieldName("z")`, `setFilterLimits(min, max)` on the same input,
/// computed with a radix sort instead of `std::sort`. Keeps its scratch memory from frame to frame.
class VoxelGrid {
 public:
  explicit VoxelGrid(const VoxelGridConfig& config) : config_(config) {}
  VoxelGridResult Filter(const Cloud& input);

 private:
  struct KeyedIndex {
    std::uint32_t key;    // PCL's linear voxel index
    std::uint32_t point;  // index into the input
  };
  VoxelGridConfig config_;
  std::vector<KeyedIndex> items_, buffer_;
  std::vector<std::uint32_t> count_;
};

/// @brief One-off `VoxelGrid(config).Filter(input)`.
VoxelGridResult VoxelGridFilter(const Cloud& input, const VoxelGridConfig& config);

}  // namespace pptrack
