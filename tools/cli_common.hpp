#pragma once
/// @file Helpers shared by the pptrack subcommands: option parsing and data locations.
#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/config.hpp"
#include "pipeline/stats.hpp"
#include "pipeline/timing.hpp"

namespace pptrack::cli {

/// @brief "a,b,c,d" (or other counts) → numbers; nullopt unless exactly `count` finite numbers.
std::optional<std::vector<float>> ParseNumberList(const std::string& text, std::size_t count);

/// @brief `$PPTRACK_DATA`, else `../shared/data` beside the source tree (set at build time).
std::string DataDir();

/// @brief Option groups: `pptrack config dump` writes each as a YAML section, `--help` lists
/// them apart.
inline constexpr const char* kRunGroup = "run";
inline constexpr const char* kOutputGroup = "output";
inline constexpr const char* kCameraGroup = "camera";
inline constexpr const char* kVoxelGroup = "voxel";
inline constexpr const char* kGroundGroup = "ground";
inline constexpr const char* kClusterGroup = "clustering";
inline constexpr const char* kPersonGroup = "person";
inline constexpr const char* kHogGroup = "hog";
inline constexpr const char* kTrackerGroup = "tracker";
inline constexpr const char* kMapGroup = "map";
inline constexpr const char* kControlGroup = "control";

/// @brief Options every detecting subcommand takes, bound to a PipelineConfig.
struct DetectorOptions {
  std::string svm_path;
  std::string classifier = "auto";  // auto: pcl with --svm, else opencv
  std::string ground_text;
  std::string intrinsics_text;
  float voxel = 0.06f;
  float min_depth = 0.0f, max_depth = 5.0f;
  float min_height = 1.3f, max_height = 2.3f, min_width = 0.1f, max_width = 8.0f;
  double min_confidence = std::numeric_limits<double>::quiet_NaN();
  bool partial_views = true;
  float max_refit_deg = GroundConfig{}.max_refit_deg;
  float max_refit_shift = GroundConfig{}.max_refit_shift_m;
  // The rest of each stage's settings. NaN / -1: derived from --voxel as PCL's people app does.
  float ground_band = std::numeric_limits<float>::quiet_NaN();
  int ground_min_inliers = -1;
  GroundConfig ground;  // max_tilt_deg, ransac_iterations, seed
  float cluster_tolerance = std::numeric_limits<float>::quiet_NaN();
  int cluster_min_points = -1, cluster_max_points = -1;
  SubclusterConfig person;  // heads, merge, prominence, min points, partial-view limits
  float height_bin = std::numeric_limits<float>::quiet_NaN();
  HogConfig hog;           // scales, search margin, stride
  std::string hog_scales;  // comma-separated; empty: HogConfig's

  void AddTo(CLI::App* app);
  /// @brief The config these options describe; false + *error for bad values.
  bool ToConfig(PipelineConfig* config, std::string* error) const;
};

/// @brief Subcommand registrations (each file adds its own).
void AddDetectCommand(CLI::App* app, int* exit_code);
void AddSampleCommand(CLI::App* app, int* exit_code);
void AddBenchCommand(CLI::App* app, int* exit_code);
void AddSimulateCommand(CLI::App* app, int* exit_code);
void AddRenderBench(CLI::App* bench, int* exit_code);
void AddTrackCommand(CLI::App* app, int* exit_code);
void AddTrackerBench(CLI::App* bench, int* exit_code);
void AddScenariosBench(CLI::App* bench, int* exit_code);
void AddEvalCommand(CLI::App* app, int* exit_code);
void AddPlanCommand(CLI::App* app, int* exit_code);
void AddConfigCommand(CLI::App* app, int* exit_code);
void AddReportCommand(CLI::App* app, int* exit_code);
void AddThermalCommand(CLI::App* app, int* exit_code);
void AddFixedCamCommand(CLI::App* app, int* exit_code);
void AddThermalPoseCommands(CLI::App* thermal, int* exit_code);  ///< synth-poses, train-poses
void AddMapBench(CLI::App* bench, int* exit_code);
void AddFollowBench(CLI::App* bench, int* exit_code);
void AddSoakBench(CLI::App* bench, int* exit_code);
void AddClusteringBench(CLI::App* bench, int* exit_code);
void AddThermalBench(CLI::App* bench, int* exit_code);
void AddSurveilCommands(CLI::App* app, int* exit_code);  ///< surveil, centre, robot
void AddSurveilBench(CLI::App* bench, int* exit_code);

}  // namespace pptrack::cli
