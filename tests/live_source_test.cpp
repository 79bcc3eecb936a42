// Live input: the newest-wins queue between a sensor and a slower pipeline, a recording played as
// a live sensor, and OpenNI2's error when no device is there (issue 8).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "pipeline/open_source.hpp"
#include "pipeline/latest_queue.hpp"
#include "pipeline/thinned_series.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/source.hpp"

namespace pptrack {
namespace {

using namespace std::chrono_literals;

TEST(ThinnedSeries, KeepsEvenlySpacedItemsInBoundedMemory) {
  ThinnedSeries<int> s(8);
  for (int i = 0; i < 7; ++i) s.Add(i);
  EXPECT_EQ(s.items(), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  s.Add(7);  // full: every other one goes, every 2nd is kept from now on
  EXPECT_EQ(s.items(), (std::vector<int>{0, 2, 4, 6}));
  for (int i = 8; i < 1000000; ++i) s.Add(i);
  EXPECT_EQ(s.added(), 1000000u);
  ASSERT_LT(s.items().size(), 8u);
  ASSERT_GE(s.items().size(), 4u);
  for (std::size_t k = 0; k < s.items().size(); ++k)
    EXPECT_EQ(s.items()[k], int(k * s.stride())) << "item k is the k·stride-th added";
  EXPECT_GT(s.items().back() + int(s.stride()) * 2, 1000000 - int(s.stride()) * 2)
      << "the kept items reach the end of the series";
}

TEST(LatestQueue, ASlowConsumerGetsTheNewestItemsAndTheRestAreCounted) {
  LatestQueue<int> queue(1);
  std::thread sensor([&] {
    for (int i = 0; i < 200; ++i) {
      queue.Push(i);
      std::this_thread::sleep_for(1ms);
    }
    queue.Close();
  });
  std::vector<int> got;
  while (auto item = queue.Pop()) {
    got.push_back(*item);
    std::this_thread::sleep_for(10ms);  // ten times slower than the sensor
  }
  sensor.join();
  ASSERT_FALSE(got.empty());
  for (std::size_t k = 1; k < got.size(); ++k) EXPECT_GT(got[k], got[k - 1]);  // in order
  EXPECT_EQ(got.back(), 199) << "the last frame is never the one dropped";
  EXPECT_EQ(queue.pushed(), 200u);
  EXPECT_EQ(queue.dropped() + got.size(), 200u);
  EXPECT_GT(queue.dropped(), 100u);
  EXPECT_LT(got.size(), 60u);
}

TEST(LatestQueue, CapacityKeepsThatManyAndPopTimesOut) {
  LatestQueue<int> queue(3);
  for (int i = 0; i < 5; ++i) queue.Push(i);
  EXPECT_EQ(queue.dropped(), 2u);
  EXPECT_EQ(queue.Pop(0ms), 2);
  EXPECT_EQ(queue.Pop(0ms), 3);
  EXPECT_EQ(queue.Pop(0ms), 4);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(queue.Pop(50ms).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 45ms);
  queue.Close();
  queue.Push(9);  // after Close: ignored
  EXPECT_FALSE(queue.Pop().has_value());
  EXPECT_TRUE(queue.closed());
}

// A recording of `n` frames at 30 fps that costs nothing to read (the simulator's rendering
// is slower than 30 fps under the sanitizers), with ground truth per frame.
class Recording final : public FrameSource {
 public:
  explicit Recording(int n) : n_(n) {}
  Status Next(Frame* f, std::string*) override {
    if (next_ == n_) return Status::kEnd;
    f->index = next_;
    f->stamp_s = next_ / 30.0;
    f->cloud = std::make_shared<Cloud>();
    truth_.assign(1, GroundTruth{});
    truth_[0].frame = next_++;
    return Status::kFrame;
  }
  std::optional<std::size_t> size() const override { return std::size_t(n_); }
  std::string NextName() const override { return "recording"; }
  const std::vector<GroundTruth>* truth() const override { return &truth_; }

 private:
  int n_, next_ = 0;
  std::vector<GroundTruth> truth_;
};

TEST(LiveSensor, ARecordingPlayedLiveDropsWhatASlowPipelineCannotTake) {
  std::string error;
  // One second of a 30 fps sensor taken by a pipeline needing 100 ms per frame.
  auto live = AsLiveSensor(std::make_unique<Recording>(30));
  EXPECT_FALSE(live->Drive(0.1, 0)) << "a recording cannot be driven";
  std::vector<int> indices;
  int with_truth = 0;
  double max_latency_ms = 0;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    Frame f;
    const auto status = live->Next(&f, &error);
    if (status == FrameSource::Status::kEnd) break;
    ASSERT_EQ(status, FrameSource::Status::kFrame) << error;
    ASSERT_TRUE(f.received.has_value());
    max_latency_ms = std::max(max_latency_ms, std::chrono::duration<double, std::milli>(
                                                  std::chrono::steady_clock::now() - *f.received)
                                                  .count());
    indices.push_back(f.index);
    // Its own ground truth came with it.
    with_truth +=
        live->truth() && live->truth()->size() == 1 && live->truth()->front().frame == f.index;
    std::this_thread::sleep_for(100ms);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // 30 fps against 10 fps: about a third taken.
  ASSERT_GE(indices.size(), 3u);
  EXPECT_LE(indices.size(), 16u);
  EXPECT_GE(live->dropped(), 14u);
  for (std::size_t k = 1; k < indices.size(); ++k) EXPECT_GT(indices[k], indices[k - 1]);
  EXPECT_EQ(indices.back(), 29);
  EXPECT_EQ(live->dropped() + indices.size(), 30u);
  EXPECT_EQ(with_truth, int(indices.size()));
  // The queue holds one, so nothing grows old in it: an unbounded queue's last frame would have
  // waited about two thirds of the run. Relative to the run's own length, so that a loaded
  // machine (slower sleeps, slower sensor thread) cannot fail it; no wall-clock limit.
  EXPECT_LT(max_latency_ms, 0.25 * 1000 * wall_s);
}

TEST(OpenNI2, NoDeviceIsAClearError) {
  std::string error;
  auto source = OpenSource("openni2", CameraIntrinsics{}, 30, &error);
  if (source) GTEST_SKIP() << "an OpenNI2 device is connected: " << source->NextName();
  EXPECT_NE(error.find("openni2: no OpenNI2 device found"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(OpenSource("openni2:/nowhere/walk.oni", CameraIntrinsics{}, 30, &error));
  EXPECT_EQ(error, "/nowhere/walk.oni: no such .oni recording");
}

}  // namespace
}  // namespace pptrack
