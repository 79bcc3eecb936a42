#pragma once
/// @file Evaluations of the thermal branch (thermal-tracking.txt §3.1, §4.3): trackers side by
/// side on one sequence (`pptrack thermal eval`), and both people detectors of §3.1 scored
/// against Pascal VOC annotations (`pptrack thermal detect`).
#include <string>
#include <vector>

#include "people/mean_shift.hpp"
#include "people/pose.hpp"
#include "people/thermal_detect.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/sim/thermal_synth.hpp"

namespace pptrack {

/// @brief One tracker's run: frame 0 holds the initial box (distance 0).
struct TrackerRun {
  std::vector<MeanShiftResult> frames;
  double ms_per_frame = 0;
};

/// @brief Eq. (31)'s error of each frame after the first against `truth` ([k] is frame k + 1;
/// NaN where the target is not visible, an empty box), and their mean over the frames where it
/// is (0 for none) [px].
std::vector<double> TrackErrors(const std::vector<ImageBox>& truth, const TrackerRun& run,
                                double* mean);

/// @brief One mean-shift tracker per config over `seq`, started on `init`, each frame read once.
bool TrackWithEach(ImageSequence& seq, const std::vector<MeanShiftConfig>& configs,
                   const ImageBox& init, std::vector<TrackerRun>* runs, std::string* error);

/// @brief Which detectors run, and where the annotations are (`annotations_dir`/<frame>.xml:
/// every person annotated; else, with `target_only`, the sequence's own ground truth, one
/// tracked target a frame: only its recall means anything; neither: not scored).
struct ThermalDetectOptions {
  bool warm = true;
  WarmRegionConfig warm_config;
  CascadePeopleDetector* cascade = nullptr;  ///< null: the cascade does not run
  std::string annotations_dir;
  bool target_only = false;
};

/// @brief Scores and times [ms, summed over the frames] of both detectors.
struct ThermalDetectResult {
  DetectionScore warm, cascade;
  double warm_ms = 0, cascade_ms = 0;
  int truths = 0;  ///< annotated people
};

/// @brief Both detectors on every frame of `seq`: detections.csv (`frame,detector,x,y,w,h`) to
/// `csv_path`, the first 6 frames (truth white, warm green, cascade orange) to `strip_path`.
bool RunThermalDetectors(ImageSequence& seq, const ThermalDetectOptions& options,
                         const std::string& csv_path, const std::string& strip_path,
                         ThermalDetectResult* result, std::string* error);

/// @brief One tracker of `pptrack bench thermal` on one condition or sequence: Eq. (31) error
/// against the truth (mean over the frames after the first where the target is visible), the
/// share of those with IoU >= 0.5 (success), frames with an error over 30 px, median time per
/// frame.
struct ThermalTrackerFigures {
  std::string name;  ///< pptrack's mean shift or OpenCV's cv::meanShift / cv::CamShift, with
                     ///< the multi- or the single-feature histogram, or OpenCV's CSRT / KCF
  double mae_px = 0, success = 0, ms_per_frame = 0;
  int far_frames = 0;
};

/// @brief pptrack's thermal tracker beside OpenCV's cv::meanShift and cv::CamShift (on the same
/// feature bins) and OpenCV's CSRT and KCF, on the same synthetic frames of `condition` (seeds
/// 1..`seeds`, `frames` each), `repeats` timing repeats; pptrack multi-feature first.
std::vector<ThermalTrackerFigures> CompareThermalTrackers(ThermalCondition condition, int seeds,
                                                          int frames, int repeats,
                                                          std::string* sequence);

/// @brief The same trackers on a real sequence, started from its first ground-truth box (every
/// frame is read into memory first); false + *error when it has no such box or a frame cannot
/// be read.
bool CompareThermalTrackers(ImageSequence& seq, int repeats,
                            std::vector<ThermalTrackerFigures>* rows, std::string* error);

/// @brief One row of the paper's Table 2: the mean Mahalanobis distance (Eq. 24) of the test
/// images of one pose to each of the model's poses, how many there are, how many were named
/// right and how many rejected.
struct PoseTableRow {
  std::string label;
  std::vector<double> mean_distance;  ///< one per model class, in the model's order
  int n = 0, named = 0, rejected = 0;
};
std::vector<PoseTableRow> PoseDistanceTable(const PoseModel& model,
                                            const std::vector<std::string>& labels,
                                            const std::vector<HuFeature>& features);

}  // namespace pptrack
