#pragma once
/// @file The result files of a tracking run (`pptrack track --out DIR`), each written by a sink
/// of its own; `pptrack report` and `pptrack eval` read them back.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/files.hpp"
#include "pipeline/run.hpp"

namespace pptrack {

class Navigator;

/// @brief What a run writes into its output directory.
struct TrackOutputOptions {
  std::string dir = "out/track";  ///< created when missing
  std::string config_yaml;        ///< written as config.yaml (the settings, to repeat the run)
  bool navigation = false;  ///< commands.jsonl, map.bt and map.png (needs the run's navigator)
  std::string video;        ///< non-empty: the annotated RGB stream (.mp4 / .avi)
  double video_fps = 30;    ///< the video's frame rate [1/s]
  int snapshots = 12;       ///< annotated frames kept in DIR/frames/ for `pptrack report`; 0: none
};

/// @brief tracks.jsonl: one JSON line per frame (tracks with state, covariance and the terms of
/// Eq. 19; the target; search points; per-stage times [ms]; live latency), an error line per
/// frame that failed. Flushed a line at a time, so a killed run keeps every completed frame.
std::unique_ptr<RunSink> TracksJsonlSink(const std::string& path, std::string* error);
/// @brief tracks_mot.csv (`frame,id,x,y,is_target`): the confirmed and occluded tracks, for
/// `pptrack eval` (ReadTracksCsv reads it).
std::unique_ptr<RunSink> MotCsvSink(const std::string& path, std::string* error);
/// @brief gt.csv of the source's ground truth (GroundTruthCsvRow), opened at the first frame
/// that has one: nothing is written for sources without ground truth.
std::unique_ptr<RunSink> GroundTruthCsvSink(const std::string& path);
/// @brief commands.jsonl: the navigator's command, mode, robot pose and map times per frame.
std::unique_ptr<RunSink> CommandsJsonlSink(const std::string& path, std::string* error);
/// @brief similarity.png at the end: the target's joint similarity and its terms over time.
std::unique_ptr<RunSink> SimilarityPlotSink(const std::string& path);
/// @brief map.bt (the octree) and map.png (floor, paths, plan, last search points) at the end.
std::unique_ptr<RunSink> MapFilesSink(const std::string& dir, Navigator& navigator);
/// @brief A handful of annotated frames spread evenly over a run of any length (DIR/frames/).
std::unique_ptr<RunSink> SnapshotSink(const std::string& dir, int max);
/// @brief The annotated RGB stream (TrackVideo); a writer that fails is dropped, the run goes on.
std::unique_ptr<RunSink> VideoSink(const std::string& path, double fps, std::string* error);

/// @brief A progress line on `out` (rewritten in place, at most every 0.5 s): frames done, rate,
/// and the time left when the source's length is known; a newline at the end.
std::unique_ptr<RunSink> ProgressSink(const std::string& prefix, std::optional<std::size_t> frames,
                                      std::FILE* out);

/// @brief Every result file of `pptrack track` in one directory, as sinks of a run.
class TrackOutputs {
 public:
  /// @brief Creates the directory, locks it for this run (OutputLock: a second run into it is
  /// refused), writes config.yaml and opens the files; nullptr + *error (naming the file) when
  /// it cannot. `navigator` is required with options.navigation.
  static std::unique_ptr<TrackOutputs> Open(const TrackOutputOptions& options, Navigator* navigator,
                                            std::string* error);
  /// @brief The sinks, for RunTracking (with any others of the caller's).
  std::vector<RunSink*> sinks() const;
  /// @brief The files written, for the run's closing line ("config.yaml, tracks.jsonl, ...").
  std::string Written() const;

 private:
  TrackOutputs() = default;
  TrackOutputOptions options_;
  std::unique_ptr<OutputLock> lock_;  // one run at a time in the folder
  std::vector<std::unique_ptr<RunSink>> sinks_;
};

// ---- a detection-only run (`pptrack detect`) ------------------------------------------------

/// @brief The detections as JSON lines (DetectionJson; ErrorJson for a frame that failed), each
/// written to `out` (flushed; none: nullptr) and to the file `path` (a RecordFile, its folder
/// made; none: empty), so a killed run keeps its frames. nullptr + *error when the file cannot
/// be created.
std::unique_ptr<DetectionSink> DetectionJsonLinesSink(std::ostream* out, const std::string& path,
                                                      std::string* error);

/// @brief The RGB frame with boxes and confidences (WriteAnnotatedImage) every `every` frames,
/// at `base` for one frame, else at BASE_NNNNNN.EXT (`several`); parent folders created.
std::unique_ptr<DetectionSink> AnnotatedImageSink(const std::string& base, int every, bool several);

/// @brief OUT.png for one frame; OUT_000007.png for frame 7 of several.
std::string ImagePathFor(const std::string& base, int index, bool several);

}  // namespace pptrack
