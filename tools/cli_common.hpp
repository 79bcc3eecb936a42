#pragma once
/// @file Helpers shared by the pptrack subcommands: option parsing and data locations.
#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/config.hpp"
#include "pipeline/settings.hpp"
#include "pipeline/stats.hpp"
#include "pipeline/timing.hpp"

namespace pptrack::cli {

/// @brief `$PPTRACK_DATA`, else `../shared/data` beside the source tree (set at build time).
std::string DataDir();

/// @brief Option groups of the command line's own options (input, output files): `pptrack
/// config dump` writes them as the "run" and "output" sections beside the settings' sections.
inline constexpr const char* kRunGroup = "run";
inline constexpr const char* kOutputGroup = "output";
inline constexpr const char* kMapGroup = "map";

/// @brief The sections of the detector's settings (SettingFields): camera to hog.
const std::vector<std::string>& DetectorSections();

/// @brief Binds the settings of `sections` (SettingFields) as flags of `cmd`, each in its
/// section's option group: a flag sets its field in *settings through the setting's own parser
/// (a bad value is CLI11's validation error). `settings` must outlive the parse.
void AddSettings(CLI::App* cmd, Settings* settings, const std::vector<std::string>& sections);

/// @brief Subcommand registrations (each file adds its own).
void AddDetectCommand(CLI::App* app, int* exit_code);
void AddSampleCommand(CLI::App* app, int* exit_code);
void AddBenchCommand(CLI::App* app, int* exit_code);
void AddSimulateCommand(CLI::App* app, int* exit_code);
void AddRecordCommand(CLI::App* app, int* exit_code);
void AddBagCommand(CLI::App* app, int* exit_code);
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
void AddBagBench(CLI::App* bench, int* exit_code);

}  // namespace pptrack::cli
