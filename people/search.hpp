#pragma once
#include <Eigen/Core>
#include <vector>

namespace pptrack {

/// @brief The order in which layer N's 8·N directions are searched for a target lost while
/// heading φ [deg] (robot-person-tracking.txt §5): start at n = floor(|φ| / (360 / 8N)), then
/// alternate around it — n, n−1, n+1, n−2, n+2, … (mod 8N). The paper's text says n, n+1, n−1,
/// …, but its worked example (N = 1, φ = 45° → 1, 0, 2, 7, 3, 6, 4, 5) turns the other way first;
/// the example is followed. For φ < 0 the directions are mirrored (see SearchPoints), so the index
/// order is the same.
std::vector<int> SearchOrder(int layer, float heading_deg);

/// @brief World points of layer N, in search order, around the last centre C: direction k at angle
/// k·360/(8N) from the world x axis (−k·360/(8N) for φ < 0), at radius d = (N + 1)·(width +
/// height) / 2, the middle of the paper's interval ((N+1)·width, (N+1)·height).
std::vector<Eigen::Vector2f> SearchPoints(const Eigen::Vector2f& center, float heading_deg,
                                          float width_m, float height_m, int layer = 1);

}  // namespace pptrack
