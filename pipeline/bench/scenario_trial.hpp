#pragma once
/// @file The experiment of robot-person-tracking.txt Table 2 on the simulator: pptrack's joint
/// likelihood against a motion-only particle filter and OpenCV's CamShift, trial by trial, and
/// CLEAR MOT / IDF1 of both filters on the crowd (`pptrack bench scenarios`).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/report/mot_eval.hpp"

namespace pptrack {

/// @brief The methods a trial compares, in the order of TrialResult's arrays.
inline constexpr const char* kTrialMethods[3] = {"joint likelihood (pptrack)",
                                                 "particle filter, motion only", "CamShift"};

/// @brief Per frame of a trial: is the target visible, and does a method hold it?
struct Timeline {
  std::vector<char> visible, held;
};

/// @brief Success as the paper's experiment counts it: the target held in ≥ 95 % of the frames in
/// which it is visible, and re-acquired within 2 s of (re)appearing (frames before a
/// (re)acquisition inside that grace are not counted). *held_fraction: the held share.
bool Succeeded(const Timeline& timeline, double fps, double* held_fraction);

/// @brief How a trial's CLEAR MOT / IDF1 are scored: matched within this on the floor, ground
/// truth under this visible fraction an ignore region (as `pptrack eval`'s defaults).
inline constexpr float kMatchRadiusM = 0.5f;
inline constexpr float kMinVisible = 0.25f;

/// @brief One trial: did each method succeed, what fraction of the visible frames did it hold, and
/// its CLEAR MOT / IDF1 over everyone (CamShift follows the target only: one hypothesis).
struct TrialResult {
  std::array<bool, 3> ok{};
  std::array<double, 3> held{};
  std::array<MotMetrics, 3> mot{};
  std::string error;  ///< non-empty: the trial could not run
};

/// @brief Scenario `spec` (a name with optional sim: parameters, e.g. `crowd?people=12`) with
/// `seed` through all three methods.
TrialResult RunScenarioTrial(const std::string& spec, std::uint32_t seed);

}  // namespace pptrack
