#include "mapping/bfs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pptrack {
namespace {

std::string Where(const Eigen::Vector2i& c) {
  return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ")";
}

/// The BFS tree on a copy of the grid with a blocked one-cell border, so that the inner loop needs
/// no bounds checks and no division: parent[i] is the padded index BFS reached i from (the start
/// is its own parent), −1 unvisited.
struct Tree {
  int pw = 0;  // padded width
  std::vector<std::int32_t> parent;
  std::int32_t Pad(const Eigen::Vector2i& c) const { return (c.y() + 1) * pw + c.x() + 1; }
  Eigen::Vector2i Cell(std::int32_t i) const { return {i % pw - 1, i / pw - 1}; }
};

/// BFS from `from`; stops when `goal` (a cell inside the grid, or none) is reached. One array,
/// one queue (the visiting order), no per-cell allocation.
Tree BfsTree(const BoolGrid& grid, const Eigen::Vector2i& from, const Eigen::Vector2i* goal) {
  const GridGeometry& g = grid.geometry;
  Tree t;
  t.pw = g.width + 2;
  const int ph = g.height + 2;
  std::vector<std::uint8_t> free(std::size_t(t.pw) * std::size_t(ph), 0);
  for (int y = 0; y < g.height; ++y)
    std::copy_n(grid.free.begin() + std::ptrdiff_t(y) * g.width, g.width,
                free.begin() + std::ptrdiff_t(y + 1) * t.pw + 1);
  t.parent.assign(free.size(), -1);
  const std::int32_t start = t.Pad(from), end = goal ? t.Pad(*goal) : -1;
  t.parent[std::size_t(start)] = start;
  if (start == end) return t;
  std::vector<std::int32_t> queue;
  queue.reserve(4096);
  queue.push_back(start);
  const std::int32_t pw = t.pw;
  // Orthogonal moves, then diagonals with the two orthogonal cells each one passes between.
  const std::int32_t step[8] = {1, -1, pw, -pw, pw + 1, pw - 1, -pw + 1, -pw - 1};
  const std::int32_t side_a[8] = {0, 0, 0, 0, 1, -1, 1, -1};
  const std::int32_t side_b[8] = {0, 0, 0, 0, pw, pw, -pw, -pw};
  std::int32_t* parent = t.parent.data();
  const std::uint8_t* f = free.data();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int32_t i = queue[head];
    for (int k = 0; k < 8; ++k) {
      const std::int32_t j = i + step[k];
      if (parent[j] >= 0 || !f[j]) continue;
      // No corner cutting: both orthogonal neighbours of a diagonal move must be free.
      if (k >= 4 && (!f[i + side_a[k]] || !f[i + side_b[k]])) continue;
      parent[j] = i;
      if (j == end) return t;
      queue.push_back(j);
    }
  }
  return t;
}

/// The path to `to` in a BFS tree (reachable when visited), or why not.
Plan Extract(const BoolGrid& grid, const Tree* tree, const Eigen::Vector2i& from,
             const Eigen::Vector2i& to) {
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
  if (!tree || tree->parent[std::size_t(tree->Pad(to))] < 0) {
    plan.reason = "goal cell " + Where(to) + " is unreachable from " + Where(from);
    return plan;
  }
  for (std::int32_t i = tree->Pad(to);; i = tree->parent[std::size_t(i)]) {
    plan.cells.push_back(tree->Cell(i));
    if (tree->parent[std::size_t(i)] == i) break;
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
    return Extract(grid, nullptr, from, to);  // names the reason before any search
  const Tree tree = BfsTree(grid, from, &to);
  return Extract(grid, &tree, from, to);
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
  const Tree tree = BfsTree(grid, start, nullptr);
  std::string reasons;
  for (std::size_t k = 0; k < goals.size(); ++k) {
    Plan p = Extract(grid, &tree, start, g.CellOf(goals[k]));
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
