#pragma once
/// @file A bounded, evenly spaced record of a series of any length.
#include <cstddef>
#include <vector>

namespace pptrack {

/// @brief Keeps at most `capacity` (even, >= 2) evenly spaced items of everything added: item 0,
/// k, 2k, ... of the series. When full, every other item kept is dropped and k doubles, so a run
/// of any length (a robot on for a day) holds the same memory after its first minutes. The
/// per-frame records of a run (the similarity plot, the robot's and the target's paths, live
/// latencies) go through it.
template <class T>
class ThinnedSeries {
 public:
  explicit ThinnedSeries(std::size_t capacity = 8192)
      : capacity_(capacity < 2 ? 2 : capacity & ~std::size_t(1)) {}

  void Add(const T& item) {
    if (added_++ % stride_ != 0) return;
    items_.push_back(item);
    if (items_.size() < capacity_) return;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < items_.size(); i += 2) items_[kept++] = items_[i];
    items_.resize(kept);
    stride_ *= 2;
  }
  /// @brief The items kept, in the order added: every stride()-th one.
  const std::vector<T>& items() const { return items_; }
  std::size_t added() const { return added_; }
  std::size_t stride() const { return stride_; }
  bool empty() const { return items_.empty(); }

 private:
  std::size_t capacity_;
  std::size_t stride_ = 1, added_ = 0;
  std::vector<T> items_;
};

}  // namespace pptrack
