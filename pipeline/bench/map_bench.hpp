#pragma once
/// @file The figures of `pptrack bench map`: OctoMap insertion of a filtered frame (a ray per
/// point, OctoMap's default, against a ray per end voxel, pptrack's), BFS on a large grid, and
/// the map of a 20 × 20 m simulated floor.
#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "mapping/bfs.hpp"
#include "pipeline/frame.hpp"

namespace pptrack {

/// @brief A frame's voxel-filtered points (leaf `leaf_m`, PCL's derived defaults) in the world
/// frame (the frame's pose, else the floor frame of its ground plane), and the camera pose.
bool FilteredWorldPoints(const Frame& frame, float leaf_m, std::vector<Eigen::Vector3f>* points,
                         Eigen::Isometry3f* T_world_camera, std::string* error);

/// @brief Medians over `repeats` insertions of `points` seen from `origin` into a fresh 0.05 m
/// tree, without [0] and with [1] end-voxel discretization.
struct InsertionFigures {
  double ms[2] = {0, 0};
  double floor_cells_equal = 0;  ///< share of the two floor projections' cells that agree
  std::size_t tree_bytes = 0;
};
InsertionFigures MeasureInsertion(const std::vector<Eigen::Vector3f>& points,
                                  const Eigen::Vector3f& origin, int repeats);

/// @brief BFS corner to corner on a 1000 × 1000 grid with 20 % random obstacles (seed 7):
/// the median of `repeats` plans and the last plan.
double MeasureBfs(int repeats, Plan* plan);

/// @brief The map of a 20 × 20 m floor with rooms and furniture at 0.05 m, from a grid of
/// spots 4 m apart with 8 views each (voxel 0.06 m), as the pipeline hands clouds over.
struct FloorMapFigures {
  int views = 0;
  double tree_mb = 0;
  std::size_t leaves = 0;
  int width = 0, height = 0;         ///< floor grid [cells]
  double known_m2 = 0, free_m2 = 0;  ///< known and traversable floor
  double insert_ms_per_view = 0, project_ms = 0, inflate_ms = 0;
  /// One view more, inserted spread as `track --map` does (all its parts) and by OctoMap's
  /// insertPointCloud into a copy of the map; then the grid projected again where it changed
  /// (Project) and from every leaf (ProjectAll), and whether both grids are the same.
  double spread_ms = 0, octomap_ms = 0, reproject_ms = 0, project_all_ms = 0;
  bool same_grid = false;
};
FloorMapFigures MeasureFloorMap();

}  // namespace pptrack
