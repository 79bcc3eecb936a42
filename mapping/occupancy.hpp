#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mapping/grid.hpp"

namespace octomap {
class OcTree;
class OcTreeNode;
}  // namespace octomap

namespace pptrack {

/// @brief Settings of the occupancy map. The world frame has z up and the floor at z = 0.
struct OccupancyConfig {
  float resolution_m = 0.05f;     ///< octree leaf size
  float max_range_m = 5.0f;       ///< rays longer than this clear space up to it, mark nothing
  float floor_margin_m = 0.05f;   ///< obstacles start this far above the floor ...
  float robot_height_m = 1.2f;    ///< ... and end at the robot's height
  float person_radius_m = 0.45f;  ///< points this close (on the floor) to a person are left out
  /// One ray per end voxel (OctoMap's `discretize`). Off: the pipeline inserts voxel-filtered
  /// clouds, one point per voxel already, so it gains nothing (docs/BENCHMARKS.md).
  bool discretize = false;
  bool IsValid(std::string* error) const;
};

/// @brief OctoMap occupancy of what the robot has seen (robot-person-tracking.txt §5–§6), and
/// its projection to the floor. The only place that includes OctoMap's headers.
class OccupancyMap {
 public:
  explicit OccupancyMap(const OccupancyConfig& config);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// @brief Inserts one scan (world-frame points seen from `sensor`) with ray casting, so the
  /// space between the sensor and each point is cleared. Points of `people` (floor positions)
  /// are left out, so people do not become walls; NaN points are skipped.
  void Insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& sensor,
              const std::vector<Eigen::Vector2f>& people = {});
  /// @brief The same insertion spread over `steps` calls of Continue() (the first 60 % cast
  /// the rays, one sorts the cells they reach, the rest update them), so a frame that goes into
  /// the map costs a fraction of one insertion. Once Continue() returns false the map is what
  /// Insert would have made. A scan still pending is finished first.
  void BeginInsert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& sensor,
                   const std::vector<Eigen::Vector2f>& people, int steps);
  /// @brief One part of the pending insertion; false when nothing is pending any more.
  bool Continue();
  /// @brief Completes the pending insertion, if any.
  void Finish();
  bool pending() const { return pending_ != nullptr; }

  /// @brief The floor grid over everything known: a cell is occupied when an occupied voxel
  /// lies between floor + margin and the robot's height above it, free when only free voxels do,
  /// unknown otherwise. After spread insertions only the columns they changed are projected
  /// again (the same grid as projecting every leaf; after Insert, all of it is). It keeps that
  /// grid in the map: not to be called from two threads at once.
  Grid2D Project() const;
  /// @brief The x, y bounds of the map's leaves [m], OctoMap's getMetricMin / getMetricMax; after
  /// spread insertions found again from the leaves at the old bounds only. {0, 0} when empty.
  /// Not to be called from two threads at once (as Project).
  void Bounds(double min[2], double max[2]) const;
  /// @brief What Project() gives, projected anew from every leaf.
  Grid2D ProjectAll() const;
  /// @brief The same over a fixed window [min, max] (world x, y), from every leaf.
  Grid2D Project(const Eigen::Vector2f& min, const Eigen::Vector2f& max) const;
  /// @brief What the map says about one point.
  Cell Query(const Eigen::Vector3f& p) const;

  /// @brief Writes the binary `.bt` file OctoMap's `octovis` opens; false + *error when not.
  bool Save(const std::string& path, std::string* error) const;
  /// @brief Reads a `.bt` file (the map's resolution comes from the file).
  static std::unique_ptr<OccupancyMap> Load(const std::string& path, const OccupancyConfig& config,
                                            std::string* error);

  std::size_t MemoryBytes() const;
  std::size_t Leaves() const;

 private:
  struct PendingScan;
  struct VoxelMarks;
  /// The floor columns (x, y keys, inclusive) changed since the last projection.
  struct Change {
    bool all = false, any = false;
    int lo[2] = {0, 0}, hi[2] = {0, 0};
  };
  void Changed(const int lo[2], const int hi[2]);
  void ApplyUpdates(const std::uint64_t* begin, const std::uint64_t* end);
  bool ApplyRecurs(octomap::OcTreeNode* node, bool just_created, int depth,
                   const std::uint64_t* begin, const std::uint64_t* end);
  OccupancyConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::unique_ptr<VoxelMarks> marks_;  // its buffer kept from scan to scan
  std::unique_ptr<PendingScan> pending_;
  void Restructured(std::uint64_t update, int depth);
  int band_[2] = {0, 0};  // the z keys of the floor grid's band, one more on each side
  int restructured_lo_[2] = {0, 0}, restructured_hi_[2] = {-1, -1};  // columns (x, y keys)
  mutable Change changed_;
  mutable Grid2D projected_;  // Project()'s last grid
  mutable bool projected_valid_ = false;
  mutable double bounds_[4] = {0, 0, 0, 0};      // the tree's metric x, y min and max
  mutable int bounds_keys_[4] = {0, 0, -1, -1};  // their first and last columns' keys
  mutable bool bounds_valid_ = false;            // the tree's bounds are bounds_
  mutable bool bounds_known_ = false;  // bounds_ were the tree's at some time since the last Insert
};

}  // namespace pptrack
