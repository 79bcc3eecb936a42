#include "mapping/bfs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pptrack {
namespace {

std::string Where(const Eigen::Vector2i& c) {
  return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ")";
}

/// parent[i]: the cell BFS reached i from (the start is its own parent); −1 unvisited. Stops
/// when `goal` (≥ 0) is reached. One array and one queue (the visiting order), no per-cell
/// allocation.
std::vector<std::int32_t> BfsTree(const BoolGrid& grid, std::int32_t start, std::int32_t goal) {
  const GridGeometry& g = grid.geometry;
  std::vector<std::int32_t> parent(std::size_t(g.width) * std::size_t(g.height), -1), queue;
  queue.reserve(1024);
  parent[std::size_t(start)] = start;
  queue.push_back(start);
  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (std::size_t head = 0; head < queue.size() && start != goal; ++head) {
    const std::int32_t i = queue[head];
    const int x = i % g.width, y = i / g.width;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
      const std::int32_t j = ny * g.width + nx;
      if (parent[std::size_t(j)] >= 0 || !grid.free[std::size_t(j)]) continue;
      // No corner cutting: both orthogonal neighbours of a diagonal move must be free.
      if (k >= 4 &&
          (!grid.free[std::size_t(y * g.width + nx)] || !grid.free[std::size_t(ny * g.width + x)]))
        continue;
      parent[std::size_t(j)] = i;
      if (j == goal) return parent;
      queue.push_back(j);
    }
  }
  return parent;
}

/// The path to `goal` in a BFS tree (reachable when visited), or why not.
Plan Extract(const BoolGrid& grid, const std::vector<std::int32_t>& parent,
             const Eigen::Vector2i& from, const Eigen::Vector2i& to) {
  const GridGeometry& g = grid.geometry;
  Plan plan;
  if (!g.Contains(to)) {
    plan.reason = "goal cell " + Where(to) + " is outside the map";
    return plan;
  }
  if (!grid.Free(to) && to != from) {
    plan.reason = "goal cell " + Where(to) + " is not traversable";
    return plan;
  }
  const std::int32_t goal = std::int32_t(g.Index(to));
  if (parent[std::size_t(goal)] < 0) {
    plan.reason = "goal cell " + Where(to) + " is unreachable from " + Where(from);
    return plan;
  }
  for (std::int32_t i = goal;; i = parent[std::size_t(i)]) {
    plan.cells.emplace_back(i % g.width, i / g.width);
    if (parent[std::size_t(i)] == i) break;
  }
  std::reverse(plan.cells.begin(), plan.cells.end());
  plan.reachable = true;
  plan.steps = int(plan.cells.size()) - 1;
  for (std::size_t k = 0; k < plan.cells.size(); ++k) {
    plan.points.push_back(g.CenterOf(plan.cells[k]));
    if (k > 0) {
      const Eigen::Vector2i d = plan.cells[k] - plan.cells[k - 1];
      plan.length_m += g.resolution * (d.x() != 0 && d.y() != 0 ? float(M_SQRT2) : 1.0f);
    }
  }
  return plan;
}

}  // namespace

Plan PlanBfsCells(const BoolGrid& grid, const Eigen::Vector2i& from, const Eigen::Vector2i& to) {
  const GridGeometry& g = grid.geometry;
  if (!g.Contains(from)) {
    Plan plan;
    plan.reason = "start cell " + Where(from) + " is outside the map";
    return plan;
  }
  if (!g.Contains(to) || (!grid.Free(to) && to != from))
    return Extract(grid, {}, from, to);  // names the reason before any search
  const std::vector<std::int32_t> parent =
      BfsTree(grid, std::int32_t(g.Index(from)), std::int32_t(g.Index(to)));
  return Extract(grid, parent, from, to);
}

Plan PlanBfs(const BoolGrid& grid, const Eigen::Vector2f& from, const Eigen::Vector2f& to) {
  return PlanBfsCells(grid, grid.geometry.CellOf(from), grid.geometry.CellOf(to));
}

Plan PlanFirstReachable(const BoolGrid& grid, const Eigen::Vector2f& from,
                        const std::vector<Eigen::Vector2f>& goals, int* index) {
  *index = -1;
  const GridGeometry& g = grid.geometry;
  const Eigen::Vector2i start = g.CellOf(from);
  Plan none;
  if (!g.Contains(start)) {
    none.reason = "start cell " + Where(start) + " is outside the map";
    return none;
  }
  if (goals.empty()) {
    none.reason = "no goals";
    return none;
  }
  // One search from the robot answers every goal.
  const std::vector<std::int32_t> parent = BfsTree(grid, std::int32_t(g.Index(start)), -1);
  std::string reasons;
  for (std::size_t k = 0; k < goals.size(); ++k) {
    Plan p = Extract(grid, parent, start, g.CellOf(goals[k]));
    if (p.reachable) {
      *index = int(k);
      return p;
    }
    reasons += (reasons.empty() ? "" : "; ") + p.reason;
  }
  none.reason = "none of the " + std::to_string(goals.size()) + " goals is reachable: " + reasons;
  return none;
}

}  // namespace pptrack
