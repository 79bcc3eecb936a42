#pragma once
/// @file The figures of `pptrack bench tracker` and `pptrack bench soak`: the tracker's update
/// time and memory with people walking in circles, and a long run's memory and live tracks
/// sampled frame by frame.
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/run.hpp"

namespace pptrack {

/// @brief The process's resident memory [MB] (/proc/self/statm; 0 where there is none).
double ResidentMb();

/// @brief `people` detections walking in circles of their own for `frames` frames at 30 fps.
struct TrackerBenchFigures {
  double median_ms = 0, p99_ms = 0;  ///< per update
  std::size_t live_tracks = 0;       ///< at the end
  double rss_mb_at_1000 = 0, rss_mb_end = 0;
};
TrackerBenchFigures MeasureTrackerUpdates(int people, int particles, int frames);

/// @brief One sample of a long run, taken every `every` frames (and at the last).
struct SoakSample {
  int frame = 0;                               ///< from 1
  double t = 0, rss_mb = 0, ms_per_frame = 0;  ///< ms: mean over the frames since the last
  int live = 0, confirmed = 0, present = 0, in_view = 0;
};

/// @brief Samples memory, live tracks and time per frame as a run goes; `on_sample` gets each
/// sample (soak.csv, the table). Growth is judged from frame `reference`.
class SoakSampler final : public RunSink {
 public:
  SoakSampler(int every, int last_frame, int reference,
              std::function<void(const SoakSample&)> on_sample);
  bool Add(const RunFrame& frame, std::string* error) override;

  double peak_mb = 0, reference_mb = 0, last_mb = 0, total_ms = 0;
  int max_live = 0, max_excess = -1000, frames = 0, present_max = 0;

 private:
  int every_, last_frame_, reference_;
  std::function<void(const SoakSample&)> on_sample_;
  double window_ms_ = 0;
  int window_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace pptrack
