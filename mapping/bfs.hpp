#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapping/grid.hpp"

namespace pptrack {

/// @brief A path on the boolean grid, or why there is none.
struct Plan {
  bool reachable = false;
  std::string reason;                   ///< why not, when not reachable
  std::vector<Eigen::Vector2i> cells;   ///< from the start cell to the goal cell, both included
  std::vector<Eigen::Vector2f> points;  ///< the cells' centres in world coordinates
  int steps = 0;                        ///< moves (cells.size() − 1)
  float length_m = 0;                   ///< along the path (diagonal moves √2 cells)
};

/// @brief Breadth-first search on the 2-D boolean array (cooperative-surveillance.txt §3.2),
/// 8-connected without corner cutting: a diagonal move needs both cells it passes between free.
/// BFS finds a path of the fewest moves. The robot's own cell counts as free (the robot is there,
/// even if inflation covers it); the goal must be traversable. Every cell is visited at most once,
/// so it always ends.
Plan PlanBfs(const BoolGrid& grid, const Eigen::Vector2f& from, const Eigen::Vector2f& to);
/// @brief The same on cells.
Plan PlanBfsCells(const BoolGrid& grid, const Eigen::Vector2i& from, const Eigen::Vector2i& to);

/// @brief The first goal of `goals` (in order) that a path reaches, e.g. the tracker's search
/// points (robot-person-tracking.txt §5); `*index` is its position, −1 when none is reachable.
Plan PlanFirstReachable(const BoolGrid& grid, const Eigen::Vector2f& from,
                        const std::vector<Eigen::Vector2f>& goals, int* index);

}  // namespace pptrack
