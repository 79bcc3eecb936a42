#include "people/euclidean_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "filters/validate.hpp"

namespace pptrack {
namespace {

struct CellPoint {
  std::uint64_t cell;
  int point;
};

std::uint64_t CellKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  // 21 bits a coordinate, offset so that negative cells sort correctly.
  constexpr std::int64_t kOff = 1 << 20;
  return (std::uint64_t(i + kOff) << 42) | (std::uint64_t(j + kOff) << 21) |
         std::uint64_t(k + kOff);
}

}  // namespace

bool ClusterConfig::IsValid(std::string* error) const {
  if (!(tolerance_m > 0.0f)) return Violation(error, "cluster tolerance_m > 0");
  if (min_points < 1) return Violation(error, "cluster min_points >= 1");
  if (max_points < min_points) return Violation(error, "cluster max_points >= min_points");
  return true;
}

std::vector<std::vector<int>> EuclideanClusters(const Cloud& cloud, const std::vector<int>& indices,
                                                const ClusterConfig& config) {
  const float tol = config.tolerance_m;
  const float tol2 = tol * tol;
  const float inv = 1.0f / tol;
  const int n = int(indices.size());

  // Points sorted by cell, then the start of each occupied cell.
  std::vector<CellPoint> grid(n);
  std::vector<std::int32_t> coord(3 * std::size_t(n));
  for (int a = 0; a < n; ++a) {
    const PointT& p = cloud[indices[a]];
    const auto i = std::int32_t(std::floor(p.x * inv));
    const auto j = std::int32_t(std::floor(p.y * inv));
    const auto k = std::int32_t(std::floor(p.z * inv));
    coord[3 * a] = i;
    coord[3 * a + 1] = j;
    coord[3 * a + 2] = k;
    grid[a] = {CellKey(i, j, k), a};
  }
  std::sort(grid.begin(), grid.end(), [](const CellPoint& l, const CellPoint& r) {
    return l.cell < r.cell || (l.cell == r.cell && l.point < r.point);
  });
  std::vector<std::uint64_t> cell_keys;
  std::vector<int> cell_start;
  for (int s = 0; s < n; ++s) {
    if (s == 0 || grid[s].cell != grid[s - 1].cell) {
      cell_keys.push_back(grid[s].cell);
      cell_start.push_back(s);
    }
  }
  cell_start.push_back(n);

  // Breadth-first flood fill over the 27 neighbouring cells.
  std::vector<char> visited(n, 0);
  std::vector<int> queue;
  std::vector<std::vector<int>> clusters;
  for (int seed = 0; seed < n; ++seed) {
    if (visited[seed]) continue;
    queue.clear();
    queue.push_back(seed);
    visited[seed] = 1;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int a = queue[q];
      const PointT& pa = cloud[indices[a]];
      const std::int32_t* c = &coord[3 * a];
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          // The three k-cells of one (i, j) column are contiguous keys: one search finds them.
          const std::uint64_t first = CellKey(c[0] + di, c[1] + dj, c[2] - 1);
          auto it = std::lower_bound(cell_keys.begin(), cell_keys.end(), first);
          for (; it != cell_keys.end() && *it <= first + 2; ++it) {
            const std::size_t cell = std::size_t(it - cell_keys.begin());
            for (int s = cell_start[cell]; s < cell_start[cell + 1]; ++s) {
              const int b = grid[s].point;
              if (visited[b]) continue;
              const PointT& pb = cloud[indices[b]];
              const float dx = pa.x - pb.x, dy = pa.y - pb.y, dz = pa.z - pb.z;
              if (dx * dx + dy * dy + dz * dz < tol2) {
                visited[b] = 1;
                queue.push_back(b);
              }
            }
          }
        }
      }
    }
    if (int(queue.size()) < config.min_points || int(queue.size()) > config.max_points) continue;
    std::vector<int> cluster;
    cluster.reserve(queue.size());
    for (int a : queue) cluster.push_back(indices[a]);
    std::sort(cluster.begin(), cluster.end());
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& l, const auto& r) { return l.size() > r.size(); });
  return clusters;
}

}  // namespace pptrack
