#pragma once
/// @file Small statistics shared by the benches and the report.
#include <algorithm>
#include <vector>

namespace pptrack {

/// @brief The median of `samples` (the mean of the middle two for an even count); 0 when there
/// are none.
inline double Median(std::vector<double> samples) {
  if (samples.empty()) return 0;
  std::sort(samples.begin(), samples.end());
  const std::size_t m = samples.size() / 2;
  return samples.size() % 2 ? samples[m] : 0.5 * (samples[m - 1] + samples[m]);
}

}  // namespace pptrack
