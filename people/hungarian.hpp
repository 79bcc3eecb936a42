#pragma once
#include <vector>

namespace pptrack {

/// @brief Minimum-total-cost assignment of rows to columns (Kuhn–Munkres, O(n³), rectangular).
/// Pairs whose cost is at least `forbidden` are never assigned. Returns, per row, its column or −1.
std::vector<int> SolveAssignment(const std::vector<std::vector<double>>& cost, double forbidden);

}  // namespace pptrack
