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

/// @brief One trial: did each method succeed, and what fraction of the visible frames did it hold?
struct TrialResult {
  std::array<bool, 3> ok{};
  std::array<double, 3> held{};
  std::string error;  ///< non-empty: the trial could not run
};

/// @brief Scenario `name` with `seed` through all three methods.
TrialResult RunScenarioTrial(const std::string& name, std::uint32_t seed);

/// @brief CLEAR MOT / IDF1 (match radius 0.5 m) of pptrack's filter [0] and the motion-only
/// filter [1] on scenario `name` with `seed`; false + *error when it cannot run.
bool RunMotTrial(const std::string& name, std::uint32_t seed, std::array<MotMetrics, 2>* results,
                 std::string* error);

}  // namespace pptrack
