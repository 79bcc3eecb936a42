#include "people/euclidean_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "filters/radix_sort.hpp"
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
  std::int64_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (int a = 0; a < n; ++a) {
    const PointT& p = cloud[indices[a]];
    const std::int32_t c[3] = {FloorToInt(p.x * inv), FloorToInt(p.y * inv), FloorToInt(p.z * inv)};
    for (int d = 0; d < 3; ++d) {
      coord[3 * a + d] = c[d];
      lo[d] = std::min<std::int64_t>(lo[d], c[d]);
      hi[d] = std::max<std::int64_t>(hi[d], c[d]);
    }
  }
  // A cell's key orders the cells by i, then j, then k, and the three k-neighbours of a cell are
  // consecutive keys. Compact (the cells' box with a cell to spare on each side, linearised) when
  // that fits 32 bits, so that a radix sort of key << 32 | point orders the points by cell, then
  // by point; otherwise 21 bits a coordinate and std::sort.
  const std::int64_t size[3] = {hi[0] - lo[0] + 3, hi[1] - lo[1] + 3, hi[2] - lo[2] + 3};
  const bool compact = n > 0 && size[0] * size[1] * size[2] < (std::int64_t(1) << 32);
  const auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return compact ? std::uint64_t(((i - lo[0] + 1) * size[1] + (j - lo[1] + 1)) * size[2] +
                                   (k - lo[2] + 1))
                   : CellKey(i, j, k);
  };
  if (compact) {
    std::vector<std::uint64_t> keyed(n), buffer;
    for (int a = 0; a < n; ++a)
      keyed[a] = key(coord[3 * a], coord[3 * a + 1], coord[3 * a + 2]) << 32 | std::uint32_t(a);
    RadixSortBits(&keyed, &buffer, 32, BitsFor(std::uint64_t(size[0] * size[1] * size[2] - 1)));
    for (int s = 0; s < n; ++s) grid[s] = {keyed[s] >> 32, int(std::uint32_t(keyed[s]))};
  } else {
    for (int a = 0; a < n; ++a)
      grid[a] = {key(coord[3 * a], coord[3 * a + 1], coord[3 * a + 2]), a};
    std::sort(grid.begin(), grid.end(), [](const CellPoint& l, const CellPoint& r) {
      return l.cell < r.cell || (l.cell == r.cell && l.point < r.point);
    });
  }
  // The occupied cells, each point's position in sorted order, and the positions themselves in
  // that order (the flood fill reads them cell by cell).
  std::vector<std::uint64_t> cell_keys;
  std::vector<int> cell_start, cell_of(n), sorted_of(n);
  std::vector<float> xyz(3 * std::size_t(n));
  for (int s = 0; s < n; ++s) {
    if (s == 0 || grid[s].cell != grid[s - 1].cell) {
      cell_keys.push_back(grid[s].cell);
      cell_start.push_back(s);
    }
    const int a = grid[s].point;
    cell_of[s] = int(cell_keys.size()) - 1;
    sorted_of[a] = s;
    const PointT& p = cloud[indices[a]];
    xyz[3 * s] = p.x, xyz[3 * s + 1] = p.y, xyz[3 * s + 2] = p.z;
  }
  cell_start.push_back(n);

  // Every cell's occupied neighbours among its 27, found once per cell (not once per point): the
  // three k-cells of one (i, j) column are contiguous keys, so one search finds them.
  const int cells = int(cell_keys.size());
  std::vector<int> neighbour_start(cells + 1), neighbours;
  neighbours.reserve(std::size_t(cells) * 9);
  for (int ci = 0; ci < cells; ++ci) {
    neighbour_start[ci] = int(neighbours.size());
    const std::int32_t* c = &coord[3 * grid[cell_start[ci]].point];
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        const std::uint64_t first = key(c[0] + di, c[1] + dj, c[2] - 1);
        auto it = std::lower_bound(cell_keys.begin(), cell_keys.end(), first);
        for (; it != cell_keys.end() && *it <= first + 2; ++it)
          neighbours.push_back(int(it - cell_keys.begin()));
      }
    }
  }
  neighbour_start[cells] = int(neighbours.size());

  // Breadth-first flood fill, seeded in input order. A cell whose points are all visited is
  // passed over (`left`: its points not visited yet), which skips nothing the search would take.
  std::vector<char> visited(n, 0);
  std::vector<int> left(cells);
  for (int ci = 0; ci < cells; ++ci) left[ci] = cell_start[ci + 1] - cell_start[ci];
  std::vector<int> queue;
  std::vector<std::vector<int>> clusters;
  for (int seed_a = 0; seed_a < n; ++seed_a) {
    const int seed = sorted_of[seed_a];
    if (visited[seed]) continue;
    queue.clear();
    queue.push_back(seed);
    visited[seed] = 1;
    --left[cell_of[seed]];
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int sa = queue[q];
      const float ax = xyz[3 * sa], ay = xyz[3 * sa + 1], az = xyz[3 * sa + 2];
      const int ci = cell_of[sa];
      for (int k = neighbour_start[ci]; k < neighbour_start[ci + 1]; ++k) {
        const int cell = neighbours[k];
        if (left[cell] == 0) continue;
        for (int sb = cell_start[cell]; sb < cell_start[cell + 1]; ++sb) {
          if (visited[sb]) continue;
          const float dx = ax - xyz[3 * sb], dy = ay - xyz[3 * sb + 1], dz = az - xyz[3 * sb + 2];
          if (dx * dx + dy * dy + dz * dz < tol2) {
            visited[sb] = 1;
            --left[cell];
            queue.push_back(sb);
          }
        }
      }
    }
    if (int(queue.size()) < config.min_points || int(queue.size()) > config.max_points) continue;
    std::vector<int> cluster;
    cluster.reserve(queue.size());
    for (int sa : queue) cluster.push_back(indices[grid[sa].point]);
    std::sort(cluster.begin(), cluster.end());
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& l, const auto& r) { return l.size() > r.size(); });
  return clusters;
}

}  // namespace pptrack
