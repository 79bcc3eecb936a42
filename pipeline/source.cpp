#include "pipeline/source.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "pipeline/latest_queue.hpp"
#include "pipeline/stop.hpp"

namespace pptrack {
namespace {

class StallGuardSource final : public FrameSource {
 public:
  StallGuardSource(std::unique_ptr<FrameSource> source, double timeout_s)
      : shared_(std::make_shared<Shared>()), timeout_s_(timeout_s) {
    shared_->source = std::move(source);
    name_ = shared_->source->NextName();
    size_ = shared_->source->size();
    std::thread([s = shared_] { Work(*s); }).detach();  // holds the source while it reads
  }
  ~StallGuardSource() override {
    std::unique_ptr<FrameSource> source;
    {
      std::lock_guard<std::mutex> lock(shared_->m);
      shared_->quit = true;  // the worker ends after the read in hand (if any)
      // With no read in hand the worker never touches the source again: it is closed here, on
      // the caller's thread, and not by the detached worker, which may still be ending as the
      // process exits (a ROS bag's destructor then unloads plugins from a dying process).
      if (!waiting_) source = std::move(shared_->source);
      shared_->cv.notify_all();
    }
  }

  Status Next(Frame* frame, std::string* error) override {
    std::unique_lock<std::mutex> lock(shared_->m);
    if (!waiting_) {
      name_ = shared_->source->NextName();
      shared_->requested = true;
      shared_->cv.notify_all();
    }
    // In slices, so that a stop (StopRequested) ends a read that hangs within 0.1 s.
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(timeout_s_ > 0 ? timeout_s_ : 1e9));
    while (!shared_->done && !StopRequested() && std::chrono::steady_clock::now() < until)
      shared_->cv.wait_until(
          lock, std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
    if (!shared_->done && StopRequested()) {
      waiting_ = true;
      return Status::kEnd;  // the run ends here; the caller sees StopRequested
    }
    if (!shared_->done) {
      waiting_ = true;  // the read goes on; the next call waits for it again
      char s[32];
      std::snprintf(s, sizeof(s), "%g", timeout_s_);
      *error = "no frame from " + name_ + " for " + s + " s (the stream stalled)";
      return Status::kStalled;
    }
    waiting_ = false;
    shared_->done = false;
    *frame = std::move(shared_->frame);
    shared_->frame = Frame{};
    if (shared_->status == Status::kError || shared_->status == Status::kGone)
      *error = shared_->error;
    return shared_->status;
  }
  std::optional<std::size_t> size() const override { return size_; }
  std::string NextName() const override { return name_; }
  // Between reads the worker is idle, so the source may be asked directly.
  const std::vector<GroundTruth>* truth() const override {
    return waiting_ ? nullptr : shared_->source->truth();
  }
  bool Drive(double v, double w) override { return !waiting_ && shared_->source->Drive(v, w); }
  std::size_t dropped() const override { return shared_->source->dropped(); }

 private:
  struct Shared {
    std::mutex m;
    std::condition_variable cv;
    bool requested = false, done = false, quit = false;
    std::unique_ptr<FrameSource> source;
    Status status = Status::kEnd;
    Frame frame;
    std::string error;
  };
  static void Work(Shared& s) {
    std::unique_lock<std::mutex> lock(s.m);
    for (;;) {
      s.cv.wait(lock, [&] { return s.requested || s.quit; });
      if (s.quit) return;
      s.requested = false;
      Frame frame;
      std::string error;
      lock.unlock();
      const Status status = s.source->Next(&frame, &error);
      lock.lock();
      s.frame = std::move(frame);
      s.error = std::move(error);
      s.status = status;
      s.done = true;
      s.cv.notify_all();
    }
  }

  std::shared_ptr<Shared> shared_;
  double timeout_s_;
  bool waiting_ = false;  // a read timed out and is still going on
  std::string name_;
  std::optional<std::size_t> size_;
};

}  // namespace

namespace {

class LiveSensorSource final : public FrameSource {
 public:
  explicit LiveSensorSource(std::unique_ptr<FrameSource> recording)
      : recording_(std::move(recording)), size_(recording_->size()) {
    reader_ = std::thread([this] { Read(); });
  }
  ~LiveSensorSource() override {
    stop_ = true;
    queue_.Close();
    reader_.join();
  }
  Status Next(Frame* frame, std::string* error) override {
    std::optional<Item> item = queue_.Pop();
    if (!item) return Status::kEnd;
    *frame = std::move(item->frame);
    *error = item->error;
    truth_ = std::move(item->truth);
    name_ = item->name;
    return item->status;
  }
  std::optional<std::size_t> size() const override { return size_; }
  std::string NextName() const override { return name_; }
  const std::vector<GroundTruth>* truth() const override { return has_truth_ ? &truth_ : nullptr; }
  std::size_t dropped() const override { return queue_.dropped(); }

 private:
  struct Item {
    Status status;
    Frame frame;
    std::string error, name;
    std::vector<GroundTruth> truth;
  };
  // The sensor: frames at their recorded pace, whether or not anyone takes them.
  void Read() {
    const auto start = std::chrono::steady_clock::now();
    std::optional<double> first;
    while (!stop_) {
      Item item;
      item.name = recording_->NextName();
      item.status = recording_->Next(&item.frame, &item.error);
      if (item.status == Status::kEnd) break;
      if (item.status == Status::kFrame) {
        if (!first) first = item.frame.stamp_s;
        const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(item.frame.stamp_s - *first));
        // In steps, so that a gap in the stamps does not keep the destructor waiting.
        while (!stop_ && std::chrono::steady_clock::now() < due)
          std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
              due - std::chrono::steady_clock::now(), std::chrono::milliseconds(50)));
        item.frame.received = std::chrono::steady_clock::now();
      }
      if (const auto* t = recording_->truth()) {
        item.truth = *t;
        has_truth_ = true;
      }
      queue_.Push(std::move(item));
    }
    queue_.Close();
  }
  std::unique_ptr<FrameSource> recording_;
  std::optional<std::size_t> size_;
  LatestQueue<Item> queue_{1};
  std::thread reader_;
  std::atomic<bool> stop_{false}, has_truth_{false};
  std::vector<GroundTruth> truth_;
  std::string name_ = "live";
};

}  // namespace

std::unique_ptr<FrameSource> AsLiveSensor(std::unique_ptr<FrameSource> recording) {
  return std::make_unique<LiveSensorSource>(std::move(recording));
}

std::unique_ptr<FrameSource> WithStallTimeout(std::unique_ptr<FrameSource> source,
                                              double timeout_s) {
  return std::make_unique<StallGuardSource>(std::move(source), timeout_s);
}

}  // namespace pptrack
