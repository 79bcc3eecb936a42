#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/report/mot_eval.hpp"

namespace pptrack {

/// @brief Median, 95th percentile and mean of one stage's time over a run [ms].
struct StageSummary {
  std::string stage;
  double median_ms = 0, p95_ms = 0, mean_ms = 0;
};

/// @brief What `pptrack report` read off a run's output directory (issue 8).
struct RunSummary {
  std::string input;                    ///< from config.yaml's "# input:" line; empty if unknown
  int frames = 0;                       ///< lines of tracks.jsonl (every frame, read or not)
  int failed_frames = 0;                ///< frames with an error
  int unreadable_lines = 0;             ///< lines that are not a frame (a run killed mid-line)
  double duration_s = 0;                ///< last stamp − first stamp
  int people = 0;                       ///< distinct confirmed track ids
  std::vector<int> target_ids;          ///< every track that was the target, in order
  int target_chosen_frame = -1;         ///< first frame with a target; -1: never
  int target_tracked_frames = 0;        ///< frames the target was confirmed or occluded
  int target_lost_frames = 0;           ///< frames after the choice with the target lost
  int alert_frames = 0;                 ///< frames with the search-failed alert raised
  double target_kept = 0;               ///< tracked / frames since the target was chosen
  double detections_per_frame = 0;      ///< mean
  std::vector<StageSummary> stages;     ///< voxel … total, those the run recorded
  std::optional<StageSummary> latency;  ///< sensor → result, for live input
  long dropped_frames = 0;              ///< live input: frames the newest-wins queue dropped
  std::optional<MotMetrics> mot;        ///< when gt.csv and tracks_mot.csv are there
  int images = 0;                       ///< images embedded in the page
  std::vector<std::string> missing;     ///< optional inputs the page goes without
};

/// @brief Reads DIR (the output directory of `pptrack track`: tracks.jsonl, and as far as they
/// are there config.yaml, similarity.png, map.png, frames/frame_*.jpg, gt.csv + tracks_mot.csv)
/// and writes one self-contained HTML page to `html` (every image embedded as a data URI, no
/// script or style from elsewhere): the summary figures, timings per stage, the target's
/// similarity plot, the trajectories on the floor (and the map), a strip of annotated frames
/// and CLEAR MOT / IDF1 against the ground truth. The page is written under a temporary name
/// and renamed. False + *error (naming the file) when DIR has no readable tracks.jsonl or the
/// page cannot be written.
bool WriteRunReport(const std::string& dir, const std::string& html, RunSummary* summary,
                    std::string* error);

}  // namespace pptrack
