#include "mapping/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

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

void DilateDisc(const std::uint8_t* in, int width, int height, int r, std::uint8_t* out) {
  if (width <= 0 || height <= 0) return;
  // The element's half width on each row offset: OpenCV's MORPH_ELLIPSE of (2r + 1)², each of
  // its rows a run centred on its middle.
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  std::vector<int> half(std::size_t(2 * r + 1), -1);
  for (int dy = 0; dy <= 2 * r; ++dy)
    for (int dx = 0; dx <= 2 * r; ++dx)
      if (disc.at<std::uint8_t>(dy, dx))
        half[std::size_t(dy)] = std::max(half[dy], std::abs(dx - r));
  // Per row, each cell's distance along x to the nearest nonzero cell of its row (a large number
  // when none); a cell is set when some row within r has one within that row's half width.
  const int far = width + 2 * r + 1;
  std::vector<int> dist(std::size_t(width) * height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = in + std::size_t(y) * width;
    int* d = dist.data() + std::size_t(y) * width;
    int last = -far;
    for (int x = 0; x < width; ++x) {
      if (row[x]) last = x;
      d[x] = x - last;
    }
    last = width + far;
    for (int x = width - 1; x >= 0; --x) {
      if (row[x]) last = x;
      d[x] = std::min(d[x], last - x);
    }
  }
  for (int y = 0; y < height; ++y) {
    std::uint8_t* o = out + std::size_t(y) * width;
    std::fill(o, o + width, std::uint8_t(0));
    for (int dy = -r; dy <= r; ++dy) {
      const int h = half[std::size_t(dy + r)];
      if (h < 0 || y + dy < 0 || y + dy >= height) continue;
      const int* d = dist.data() + std::size_t(y + dy) * width;
      for (int x = 0; x < width; ++x) o[x] |= d[x] <= h ? 255 : 0;
    }
  }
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
    const cv::Mat in = occupied.clone();
    DilateDisc(in.data, g.width, g.height, r, occupied.data);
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
