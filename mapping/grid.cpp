#include "mapping/grid.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "filters/validate.hpp"

namespace pptrack {

Eigen::Vector2i GridGeometry::CellOf(const Eigen::Vector2f& p) const {
  return {int(std::floor((p.x() - origin.x()) / resolution)),
          int(std::floor((p.y() - origin.y()) / resolution))};
}

Eigen::Vector2f GridGeometry::CenterOf(const Eigen::Vector2i& c) const {
  return origin + resolution * Eigen::Vector2f(c.x() + 0.5f, c.y() + 0.5f);
}

bool TraversabilityConfig::IsValid(std::string* error) const {
  if (!(robot_radius_m >= 0 && robot_radius_m < 5))
    return Violation(error, "0 <= robot_radius_m < 5");
  if (!(clearance_m >= 0 && clearance_m < 5)) return Violation(error, "0 <= clearance_m < 5");
  return true;
}

BoolGrid Traversable(const Grid2D& grid, const TraversabilityConfig& config) {
  const GridGeometry& g = grid.geometry;
  BoolGrid out;
  out.geometry = g;
  out.free.assign(grid.cells.size(), 0);
  if (grid.cells.empty()) return out;
  cv::Mat occupied(g.height, g.width, CV_8U);
  for (std::size_t i = 0; i < grid.cells.size(); ++i)
    occupied.data[i] = grid.cells[i] == Cell::kOccupied ? 255 : 0;
  // A cell is blocked when an obstacle lies within the robot's radius of its centre.
  const int r =
      int(std::floor((config.robot_radius_m + config.clearance_m) / g.resolution + 1e-4f));
  if (r > 0) {
    const cv::Mat disc =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
    cv::dilate(occupied, occupied, disc);
  }
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    const bool known_ok = grid.cells[i] == Cell::kFree ||
                          (grid.cells[i] == Cell::kUnknown && config.unknown_traversable);
    out.free[i] = known_ok && occupied.data[i] == 0;
  }
  return out;
}

bool ParseBoolGrid(const std::vector<std::string>& rows, float resolution, BoolGrid* grid,
                   std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = "grid: " + why;
    return false;
  };
  if (rows.empty() || rows[0].empty()) return fail("no cells");
  BoolGrid g;
  g.geometry.resolution = resolution;
  g.geometry.width = int(rows[0].size());
  g.geometry.height = int(rows.size());
  g.free.resize(std::size_t(g.geometry.width) * g.geometry.height);
  for (int r = 0; r < g.geometry.height; ++r) {
    const std::string& row = rows[std::size_t(r)];
    if (int(row.size()) != g.geometry.width)
      return fail("row " + std::to_string(r + 1) + " has " + std::to_string(row.size()) +
                  " cells, the first has " + std::to_string(g.geometry.width));
    const int y = g.geometry.height - 1 - r;
    for (int x = 0; x < g.geometry.width; ++x) {
      const char ch = row[std::size_t(x)];
      if (ch != '#' && ch != '.')
        return fail(std::string("cell '") + ch + "' in row " + std::to_string(r + 1) +
                    " (use '#' blocked, '.' free)");
      g.free[g.geometry.Index({x, y})] = ch == '.';
    }
  }
  *grid = std::move(g);
  return true;
}

}  // namespace pptrack
