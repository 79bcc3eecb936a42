#include "people/search.hpp"

#include <cmath>

namespace pptrack {

std::vector<int> SearchOrder(int layer, float heading_deg) {
  const int m = 8 * layer;
  const float step = 360.0f / float(m);
  const int n = int(std::floor(std::fabs(heading_deg) / step)) % m;
  std::vector<int> order{n};
  for (int k = 1; int(order.size()) < m; ++k) {
    order.push_back(((n - k) % m + m) % m);
    if (int(order.size()) < m) order.push_back((n + k) % m);
  }
  return order;
}

std::vector<Eigen::Vector2f> SearchPoints(const Eigen::Vector2f& center, float heading_deg,
                                          float width_m, float height_m, int layer) {
  const float step = 2.0f * float(M_PI) / float(8 * layer);
  const float sign = heading_deg < 0 ? -1.0f : 1.0f;
  const float d = float(layer + 1) * 0.5f * (width_m + height_m);
  std::vector<Eigen::Vector2f> points;
  for (int k : SearchOrder(layer, heading_deg)) {
    const float a = sign * float(k) * step;
    points.push_back(center + d * Eigen::Vector2f(std::cos(a), std::sin(a)));
  }
  return points;
}

}  // namespace pptrack
