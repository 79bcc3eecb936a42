#pragma once
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

namespace pptrack {

/// @brief A bounded queue between a sensor (its driver's callback thread) and a pipeline that
/// may be slower: when it is full, a new item pushes out the oldest, so the pipeline always gets
/// the newest frames and the sensor never waits (issue 8). Thread-safe; one or more producers,
/// one consumer.
template <typename T>
class LatestQueue {
 public:
  explicit LatestQueue(std::size_t capacity = 1) : capacity_(capacity ? capacity : 1) {}

  /// @brief Adds an item; the oldest waiting one is dropped (and counted) when full.
  void Push(T item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (closed_) return;
      if (items_.size() == capacity_) {
        items_.pop_front();
        ++dropped_;
      }
      items_.push_back(std::move(item));
      ++pushed_;
    }
    ready_.notify_one();
  }

  /// @brief No more items will come (the stream ended); Pop returns what is left, then nothing.
  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

  /// @brief The oldest waiting item; waits for one up to `timeout` (for ever by default).
  /// Empty when closed and drained, or when the timeout passed.
  std::optional<T> Pop(std::optional<std::chrono::milliseconds> timeout = std::nullopt) {
    std::unique_lock<std::mutex> lock(mutex_);
    auto ready = [&] { return closed_ || !items_.empty(); };
    if (timeout)
      ready_.wait_for(lock, *timeout, ready);
    else
      ready_.wait(lock, ready);
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  bool closed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_ && items_.empty();
  }
  /// @brief Items pushed out unread because the consumer was slower than the producer.
  std::size_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }
  std::size_t pushed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pushed_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
  std::size_t capacity_;
  std::size_t dropped_ = 0, pushed_ = 0;
  bool closed_ = false;
};

}  // namespace pptrack
