#pragma once
/// @file Helpers shared by the pptrack subcommands: option parsing and data locations.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/config.hpp"

namespace pptrack::cli {

/// @brief "a,b,c,d" (or other counts) → numbers; nullopt unless exactly `count` finite numbers.
std::optional<std::vector<float>> ParseNumberList(const std::string& text, std::size_t count);

/// @brief `$PPTRACK_DATA`, else `../shared/data` beside the source tree (set at build time).
std::string DataDir();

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
void AddMapBench(CLI::App* bench, int* exit_code);
void AddFollowBench(CLI::App* bench, int* exit_code);
void AddSoakBench(CLI::App* bench, int* exit_code);

}  // namespace pptrack::cli
