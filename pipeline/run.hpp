#pragma once
/// @file The per-frame loop of a tracking run, as library code: `pptrack track`, the benches, the
/// tests and any other caller (a ROS node) run frames through the same function.
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/people_tracking.hpp"
#include "pipeline/source.hpp"

namespace pptrack {

class Navigator;
struct NavigationStep;

/// @brief Everything one frame of a run produced; every sink sees the same record.
struct RunFrame {
  int sequence = 0;  ///< the loop's count of frames asked for, from 0 (error records use it)
  const Frame* frame = nullptr;
  const TrackingResult* result = nullptr;
  const NavigationStep* navigation = nullptr;  ///< the navigator's step, when the run has one
  double process_ms = 0;                       ///< detection + tracking wall time [ms]
  std::optional<double> latency_ms;  ///< live sources: sensor → result (after navigation) [ms]
  std::size_t dropped = 0;           ///< frames the live source dropped so far
  const std::vector<GroundTruth>* truth = nullptr;  ///< the source's ground truth of this frame
};

struct RunSummary;

/// @brief Where a run's results go: files (tracks.jsonl, ...), a window, a bench's tallies. The
/// loop calls Add once per processed frame, Failed for a frame the source could not deliver,
/// and Finish once at the end (the navigator's map then complete).
class RunSink {
 public:
  virtual ~RunSink() = default;
  /// @brief One processed frame; false + *error when this sink could not keep it (a write that
  /// failed: the run ends after this frame, RunSummary::write_errors).
  virtual bool Add(const RunFrame& frame, std::string* error) = 0;
  /// @brief A frame the source could not deliver (kError) or the stall that ends the run.
  virtual bool Failed(int /*sequence*/, const std::string& /*why*/, std::string* /*error*/) {
    return true;
  }
  /// @brief After the last frame; false + *error when a result could not be written.
  virtual bool Finish(const RunSummary& /*summary*/, std::string* /*error*/) { return true; }
  /// @brief True once the sink wants the run to end (a viewer window closed).
  virtual bool StopRequested() const { return false; }
  /// @brief What it wrote, for the run's closing line ("map.bt, map.png"); empty: nothing.
  virtual std::string Written() const { return {}; }
};

/// @brief How a run is driven.
struct RunOptions {
  /// Wait until each frame's stamp (offset from the first) has passed: play a recording at its
  /// recorded speed. A slower pipeline just runs behind.
  bool realtime = false;
  /// With a navigator: send its velocity command to the source (the simulator executes it).
  bool drive = true;
  /// T_world_camera by frame index (`track --poses`); empty: the frames' own poses.
  std::vector<std::pair<double, Eigen::Isometry3f>> poses;
  /// Further trackers fed the same detections (the benches' baselines): TrackingResult::also.
  std::vector<Tracker*> also;
  /// Polled before each frame and during waits, beside the process-wide StopRequested: true
  /// ends the run after the frame in hand.
  std::function<bool()> stop_requested;
  /// Errors as they happen (a frame that failed, a sink that failed), one line each.
  std::function<void(const std::string&)> log;
};

/// @brief What a run did.
struct RunSummary {
  int frames = 0;             ///< frames the source delivered or failed to (stall excluded)
  int failed = 0;             ///< frames that failed (the source's or the detector's error)
  int target_frames = 0;      ///< frames with a confirmed / occluded target
  std::string stalled;        ///< non-empty: the input stalled, this is why (the run ended there)
  std::string gone;           ///< non-empty: the input is gone (a device unplugged), this is why
  bool stopped = false;       ///< ended by a stop (StopRequested, stop_requested)
  bool sink_stopped = false;  ///< ended by a sink (a viewer window closed)
  std::size_t dropped = 0;    ///< frames a live source dropped
  /// Latencies of a live source [ms]: median, 95th percentile, max (all 0 otherwise).
  bool live = false;
  double latency_median_ms = 0, latency_p95_ms = 0, latency_max_ms = 0;
  std::vector<std::string> first_errors;  ///< the first few reasons a frame failed
  /// Results that could not be written (a full disk), each naming its file: the first one
  /// ends the run after the frame in hand; the files keep their whole records before it.
  std::vector<std::string> write_errors;
};

/// @brief Reads `source` to its end (or a stall, a stop, a sink's stop): each frame through
/// `tracking`, then `navigator` when given (its command driven into the source with
/// options.drive), then every sink. After the last frame the navigator's pending map insertion
/// is completed and each sink's Finish is called.
RunSummary RunTracking(FrameSource& source, PeopleTracking& tracking, Navigator* navigator,
                       const std::vector<RunSink*>& sinks, const RunOptions& options = {});

/// @brief Where a detection-only run's results go (`pptrack detect`): one call per frame.
class DetectionSink {
 public:
  virtual ~DetectionSink() = default;
  /// @brief One detected frame (`result.ok` false: the detector failed on it); false + *error
  /// when this sink could not keep it (the run ends after this frame).
  virtual bool Add(const Frame& frame, const DetectionResult& result, std::string* error) = 0;
  /// @brief A frame the source could not deliver: its index in the run, the name it would have.
  virtual bool Failed(int /*sequence*/, const std::string& /*name*/, const std::string& /*why*/,
                      std::string* /*error*/) {
    return true;
  }
  /// @brief After the last frame: close the files; false + *error when one failed.
  virtual bool Finish(std::string* /*error*/) { return true; }
  /// @brief What it wrote, for the run's closing line; empty: nothing.
  virtual std::string Written() const { return {}; }
};

/// @brief What a detection-only run did.
struct DetectionRunSummary {
  int frames = 0;                         ///< frames the source delivered or failed to
  int failed = 0;                         ///< frames that failed (source, detector)
  int people = 0;                         ///< people found over all frames
  bool stopped = false;                   ///< ended by a stop (StopRequested)
  std::string gone;                       ///< as RunSummary::gone
  std::vector<std::string> write_errors;  ///< as RunSummary::write_errors
};

/// @brief Reads `source` to its end, each frame through `detector` then every sink; `log` gets
/// each failure ("error: ...") and a warning when HOG is asked for but a frame has no colour.
DetectionRunSummary RunDetection(FrameSource& source, PeopleDetector& detector,
                                 const std::vector<DetectionSink*>& sinks,
                                 const std::function<void(const std::string&)>& log);

/// @brief `poses` fit a source of `frames` frames (when known): stamps increasing, one per
/// frame at least. False + *error (naming `name` and the entry) otherwise.
bool CheckPoses(const std::vector<std::pair<double, Eigen::Isometry3f>>& poses,
                std::optional<std::size_t> frames, const std::string& name, std::string* error);

}  // namespace pptrack
