#include "pipeline/run.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "mapping/navigation.hpp"
#include "pipeline/stop.hpp"
#include "pipeline/thinned_series.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kFirstErrors = 3;  // reasons kept for the summary

/// The loop's state between frames.
class Run {
 public:
  Run(FrameSource& source, PeopleTracking& tracking, Navigator* navigator,
      const std::vector<RunSink*>& sinks, const RunOptions& options)
      : source_(source),
        tracking_(tracking),
        navigator_(navigator),
        sinks_(sinks),
        options_(options),
        start_(Clock::now()) {}

  RunSummary operator()() {
    for (int i = 0;; ++i) {
      if (StopRequested()) break;
      Frame frame;
      std::string error;
      const auto status = source_.Next(&frame, &error);
      if (status == FrameSource::Status::kEnd) {
        summary_.stopped = pptrack::StopRequested();  // a read that hung, ended by the stop
        break;
      }
      if (status == FrameSource::Status::kStalled) {  // the run ends; what it has is written
        summary_.stalled = error;
        SourceFailed(i, error);
        break;
      }
      if (status == FrameSource::Status::kGone) {  // likewise: a device unplugged
        summary_.gone = error;
        SourceFailed(i, error);
        break;
      }
      ++summary_.frames;
      if (status == FrameSource::Status::kError) {
        ++summary_.failed;
        SourceFailed(i, error);
        continue;
      }
      if (options_.realtime && !WaitForStamp(frame.stamp_s)) break;
      Process(i, &frame);
    }
    Finish();
    return summary_;
  }

 private:
  bool StopRequested() {
    if (!summary_.write_errors.empty()) return true;  // the rest could not be kept either
    if (pptrack::StopRequested() || (options_.stop_requested && options_.stop_requested()))
      return summary_.stopped = true;
    for (const RunSink* s : sinks_)
      if (s->StopRequested()) return summary_.sink_stopped = true;
    return false;
  }

  /// Frame k waits until its stamp's offset from the first has passed, a slice at a time so that
  /// a stop is seen within 0.1 s. False when stopped while waiting.
  bool WaitForStamp(double stamp_s) {
    if (!first_stamp_) first_stamp_ = stamp_s;
    const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(stamp_s - *first_stamp_));
    while (Clock::now() < due) {
      if (pptrack::StopRequested() || (options_.stop_requested && options_.stop_requested())) {
        summary_.stopped = true;
        return false;
      }
      std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(100)));
    }
    return true;
  }

  void Log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }

  void NoteError(const std::string& why) {
    if (summary_.first_errors.size() < kFirstErrors) summary_.first_errors.push_back(why);
  }

  void SourceFailed(int sequence, const std::string& why) {
    Log("error: " + why);
    NoteError(why);
    for (RunSink* s : sinks_) {
      std::string error;
      if (!s->Failed(sequence, why, &error)) SinkFailed(error);
    }
  }

  void SinkFailed(const std::string& error) {
    Log(error);
    summary_.write_errors.push_back(error);
  }

  void Process(int sequence, Frame* frame) {
    if (!options_.poses.empty())
      frame->T_world_camera = options_.poses[std::size_t(frame->index)].second;
    const auto t0 = Clock::now();
    const TrackingResult r = tracking_.Process(*frame, options_.also);
    RunFrame record;
    record.sequence = sequence;
    record.frame = frame;
    record.result = &r;
    record.process_ms = MsSince(t0);
    if (!r.detection.ok) {
      ++summary_.failed;
      NoteError(r.detection.error);
    }
    std::optional<NavigationStep> step;
    if (navigator_) {
      step = navigator_->Step(r);
      if (options_.drive) source_.Drive(step->command.v, step->command.w);
      record.navigation = &*step;
    }
    if (frame->received) {  // a live source: sensor → result
      const double latency = MsSince(*frame->received);
      record.latency_ms = latency;
      record.dropped = source_.dropped();
      latencies_.Add(latency);
      summary_.latency_max_ms = std::max(summary_.latency_max_ms, latency);
    }
    record.truth = source_.truth();
    for (const auto& t : r.tracks.tracks)
      summary_.target_frames +=
          t.is_target && (t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded);
    for (RunSink* s : sinks_) {
      std::string error;
      if (!s->Add(record, &error)) SinkFailed(error);
    }
  }

  void Finish() {
    summary_.dropped = source_.dropped();
    if (!latencies_.empty()) {  // percentiles of an evenly spaced sample on long runs
      std::vector<double> l = latencies_.items();
      std::sort(l.begin(), l.end());
      summary_.live = true;
      summary_.latency_median_ms = l[l.size() / 2];
      summary_.latency_p95_ms = l[std::min(l.size() - 1, l.size() * 95 / 100)];
    }
    if (navigator_) navigator_->FinishMap();
    for (RunSink* s : sinks_) {
      std::string error;
      if (!s->Finish(summary_, &error)) SinkFailed(error);
    }
  }

  FrameSource& source_;
  PeopleTracking& tracking_;
  Navigator* navigator_;
  const std::vector<RunSink*>& sinks_;
  const RunOptions& options_;
  const Clock::time_point start_;
  std::optional<double> first_stamp_;
  ThinnedSeries<double> latencies_;
  RunSummary summary_;
};

}  // namespace

RunSummary RunTracking(FrameSource& source, PeopleTracking& tracking, Navigator* navigator,
                       const std::vector<RunSink*>& sinks, const RunOptions& options) {
  return Run(source, tracking, navigator, sinks, options)();
}

bool CheckPoses(const std::vector<std::pair<double, Eigen::Isometry3f>>& poses,
                std::optional<std::size_t> frames, const std::string& name, std::string* error) {
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (!(poses[i].first > poses[i - 1].first)) {
      *error = name + ": timestamps are not increasing at entry " + std::to_string(i + 1);
      return false;
    }
  }
  if (frames && poses.size() < *frames) {
    *error = name + " has " + std::to_string(poses.size()) + " poses, the input has " +
             std::to_string(*frames) + " frames";
    return false;
  }
  return true;
}

DetectionRunSummary RunDetection(FrameSource& source, PeopleDetector& detector,
                                 const std::vector<DetectionSink*>& sinks,
                                 const std::function<void(const std::string&)>& log) {
  DetectionRunSummary s;
  bool warned_no_color = false;
  for (int i = 0; s.write_errors.empty() && !(s.stopped = StopRequested()); ++i) {
    Frame frame;
    std::string error;
    const std::string name = source.NextName();
    const FrameSource::Status status = source.Next(&frame, &error);
    if (status == FrameSource::Status::kEnd) break;
    if (status == FrameSource::Status::kGone) {  // a device unplugged: what came before is kept
      log("error: " + error);
      s.gone = error;
      break;
    }
    ++s.frames;
    if (status == FrameSource::Status::kError) {
      log("error: " + error);
      for (DetectionSink* sink : sinks) {
        std::string e;
        if (!sink->Failed(i, name, error, &e)) {
          log("error: " + e);
          s.write_errors.push_back(e);
        }
      }
      ++s.failed;
      continue;
    }
    if (!frame.has_color && detector.config().use_hog && !warned_no_color) {
      log("warning: " + frame.name +
          ": cloud has no colour; running without colour and HOG confirmation");
      warned_no_color = true;
    }
    const DetectionResult r = detector.Detect(frame);
    for (DetectionSink* sink : sinks) {
      std::string e;
      if (!sink->Add(frame, r, &e)) {
        log("error: " + e);
        s.write_errors.push_back(e);
      }
    }
    if (!r.ok) {
      log("error: " + frame.name + ": " + r.error);
      ++s.failed;
      continue;
    }
    s.people += int(r.people.size());
  }
  for (DetectionSink* sink : sinks) {
    std::string e;
    if (!sink->Finish(&e)) {
      log("error: " + e);
      s.write_errors.push_back(e);
    }
  }
  return s;
}

}  // namespace pptrack
