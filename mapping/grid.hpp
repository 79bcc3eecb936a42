#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace pptrack {

/// @brief What the map knows about one floor cell.
enum class Cell : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// @brief Geometry shared by the floor grids: cell (0, 0) has its corner at `origin`, x along
/// columns, y along rows, square cells of `resolution` metres.
struct GridGeometry {
  float resolution = 0.05f;
  Eigen::Vector2f origin{0.0f, 0.0f};
  int width = 0, height = 0;

  bool Contains(const Eigen::Vector2i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.x() < width && c.y() < height;
  }
  Eigen::Vector2i CellOf(const Eigen::Vector2f& p) const;
  Eigen::Vector2f CenterOf(const Eigen::Vector2i& c) const;
  std::size_t Index(const Eigen::Vector2i& c) const {
    return std::size_t(c.y()) * std::size_t(width) + std::size_t(c.x());
  }
};

/// @brief The floor as free / occupied / unknown cells (the projection of the 3-D map).
struct Grid2D {
  GridGeometry geometry;
  std::vector<Cell> cells;  ///< row-major, geometry.width × geometry.height

  Grid2D() = default;
  Grid2D(const GridGeometry& g, Cell fill)
      : geometry(g), cells(std::size_t(g.width) * std::size_t(g.height), fill) {}
  Cell at(const Eigen::Vector2i& c) const { return cells[geometry.Index(c)]; }
  Cell& at(const Eigen::Vector2i& c) { return cells[geometry.Index(c)]; }
};

/// @brief The boolean array of cooperative-surveillance.txt §3.2: 1 where the robot may be.
struct BoolGrid {
  GridGeometry geometry;
  std::vector<std::uint8_t> free;  ///< row-major; 1 traversable, 0 not

  bool Free(const Eigen::Vector2i& c) const {
    return geometry.Contains(c) && free[geometry.Index(c)] != 0;
  }
};

/// @brief How the floor grid becomes the boolean array.
struct TraversabilityConfig {
  float robot_radius_m = 0.25f;      ///< obstacles are inflated by this much ...
  float clearance_m = 0.1f;          ///< ... plus this margin, so that paths keep clear of them
  bool unknown_traversable = false;  ///< unknown cells count as free (exploring) or not (safe)
  bool IsValid(std::string* error) const;
};

/// @brief Occupied cells inflated by the robot's radius (a disc, with OpenCV's dilation); unknown
/// cells blocked unless `unknown_traversable`.
BoolGrid Traversable(const Grid2D& grid, const TraversabilityConfig& config);

/// @brief Parses a handmade grid for tests and examples: rows top (largest y) to bottom, '#'
/// blocked,
/// '.' free; the rows must have one length.
bool ParseBoolGrid(const std::vector<std::string>& rows, float resolution, BoolGrid* grid,
                   std::string* error);

}  // namespace pptrack
