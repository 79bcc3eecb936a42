#pragma once
/// @file Independent trials on a pool of threads.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace pptrack {

/// @brief The threads a bench uses by default: one per core.
inline int DefaultJobs() { return int(std::max(1u, std::thread::hardware_concurrency())); }

/// @brief Calls `run(i)` for every i in [0, n) on `jobs` threads (at least one), which take the
/// indices in order; returns when all are done. `run` writes only its own i's results.
template <typename Run>
void RunInPool(std::size_t n, int jobs, Run run) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) run(i);
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

}  // namespace pptrack
