#pragma once
/// @file The measurement behind `pptrack bench clustering`: every detection stage's time, the
/// points in and out of each and the people found on one frame, beside PCL's
/// GroundBasedPeopleDetectionApp on the same frame with the same settings and ground plane; the
/// table, CSV and plot it is reported in.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/bench/pcl_reference.hpp"
#include "pipeline/config.hpp"
#include "pipeline/frame.hpp"
#include "pipeline/ground_truth.hpp"

namespace pptrack {

/// @brief One frame measured: a recorded cloud, or a simulated crowd with its ground truth.
struct ClusteringInput {
  std::string name;
  Frame frame;
  std::optional<std::vector<GroundTruth>> truth;
  int people = -1;  ///< simulated people (all, seen or not); -1: a recording
};

/// @brief What is loaded: PCD files (or directories of them), and for each size "WxH" a crowd of
/// each count, rendered by the simulator at frame `sim_frame` (people walked into place).
struct ClusteringInputSpec {
  std::vector<std::string> paths;
  std::vector<int> crowds;
  std::vector<std::string> sizes;
  int sim_frame = 30;
};
bool LoadClusteringInputs(const ClusteringInputSpec& spec, std::vector<ClusteringInput>* inputs,
                          std::string* error);

/// @brief How one input is measured and matched.
struct ClusteringMeasureOptions {
  int repeats = 20;          ///< runs per input (medians)
  double match_m = 0.10;     ///< both detectors found a person: feet this close
  double truth_m = 0.30;     ///< a detection is a true positive this close to a visible person
  float min_visible = 0.5f;  ///< ground truth counts from this visible fraction
};

/// @brief One input with one setting: medians [ms] and counts.
struct ClusteringRow {
  std::string input, setting;
  std::size_t points_in = 0, points_voxel = 0, points_above = 0;
  int clusters = 0, ours = 0, pcl = -1, both = -1, truth = -1, people = -1;
  double voxel = 0, ground = 0, cluster = 0, subcluster = 0, hog = 0, detection = 0, tracking = 0,
         map = 0, map_part = 0, map_spread = 0, pcl_ms = NAN;
  double ours_precision = NAN, ours_recall = NAN, pcl_precision = NAN, pcl_recall = NAN;
  /// @brief The worst frame of one core: detection, tracking and the longest map part.
  double frame_ms() const { return detection + tracking + map_part; }
};

/// @brief PCL's app configured as `config` with the camera `intrinsics`; `default_svm` when the
/// config names no SVM file.
ReferenceConfig ReferenceConfigFor(const PipelineConfig& config, const CameraIntrinsics& intrinsics,
                                   const std::string& default_svm);

/// @brief `options.repeats` runs of pptrack's stages (and of `reference` unless null, alternating
/// repeat by repeat) on `input` with `config`, then the octree insertion of its voxel cloud, whole
/// and spread over NavigationConfig::spread_steps() frames as `track --map` does.
bool MeasureClustering(const ClusteringInput& input, PipelineConfig config,
                       const std::string& setting, PclReferenceDetector* reference,
                       const ClusteringMeasureOptions& options, ClusteringRow* row,
                       std::string* error);

/// @brief The table's header and one row (as `bench clustering` prints them), and the CSV's.
std::string ClusteringTableHeader();
std::string ClusteringTableRow(const ClusteringRow& row);
std::string ClusteringCsvHeader();
std::string ClusteringCsvRow(const ClusteringRow& row);

/// @brief Time per frame against points and against people (640 × 480 crowds), pptrack and
/// PCL's app, for the rows of the first setting; a PNG of two panels.
bool WriteClusteringPlot(const std::vector<ClusteringRow>& rows, const std::string& png,
                         std::string* error);

}  // namespace pptrack
