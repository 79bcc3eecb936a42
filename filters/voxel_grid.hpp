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
/// computed with one hash-table look-up per run of neighbouring points in one voxel instead of
/// PCL's `std::sort` of all points. Keeps its scratch memory from frame to frame.
class VoxelGrid {
 public:
  explicit VoxelGrid(const VoxelGridConfig& config) : config_(config) {}
  VoxelGridResult Filter(const Cloud& input);

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  struct Cell {  // (floor(x / leaf), floor(y / leaf), floor(z / leaf))
    std::int32_t c[3];
    bool operator==(const Cell& o) const {
      return c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2];
    }
  };
  struct Accumulator {  // one voxel: its cell and the sums of its points (float, as PCL's)
    Cell cell;
    std::uint32_t count = 0;
    float x = 0, y = 0, z = 0, r = 0, g = 0, b = 0, a = 0;
  };
  std::size_t Hash(const Cell& c) const {  // Fibonacci hashing into the table's size
    const std::uint64_t h = (std::uint64_t(std::uint32_t(c.c[0])) * 73856093u) ^
                            (std::uint64_t(std::uint32_t(c.c[1])) * 19349663u) ^
                            (std::uint64_t(std::uint32_t(c.c[2])) * 83492791u);
    return std::size_t((h * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void Grow();  // doubles the table and re-inserts every voxel

  VoxelGridConfig config_;
  std::vector<std::uint32_t> table_;  // hash slot -> index into voxels_, kEmpty when free
  int shift_ = 54;
  std::vector<Accumulator> voxels_;  // in order of first appearance
  // voxels_ sorted by PCL's linear voxel index: index << 32 | position in voxels_
  std::vector<std::uint64_t> keys_, sort_buffer_;
};

/// @brief One-off `VoxelGrid(config).Filter(input)`.
VoxelGridResult VoxelGridFilter(const Cloud& input, const VoxelGridConfig& config);

}  // namespace pptrack
