#pragma once
/// @file Synthetic thermal sequences with ground truth (thermal-tracking.txt §4.2's three
/// conditions, made by the project): warm people on a cooler background, 320 × 240, 8-bit.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "people/mean_shift.hpp"

namespace pptrack {

/// @brief The thesis's Table 3 conditions, as the project renders them.
enum class ThermalCondition {
  kS1,  ///< a warm object of the target's brightness (a vehicle) passes behind it
  kS2,  ///< a global gain / offset drift; a hotter object (a lamp) drifts into its grey
  kS3,  ///< two people of one brightness cross, the other partly hiding the target
};

/// @brief A rendered sequence: the frames and the target's box in each (§4.2: head to feet, the
/// torso's width), plus the other warm thing's box.
struct ThermalSequence {
  std::string name;
  std::vector<cv::Mat> frames;  ///< 8-bit grey, 320 × 240
  std::vector<ImageBox> truth;  ///< the target
  std::vector<ImageBox> other;  ///< the distractor (S1 vehicle, S2 lamp, S3 second person)
};

/// @brief "s1", "s2", "s3" → the condition; false for anything else.
bool ParseThermalCondition(const std::string& name, ThermalCondition* condition);

/// @brief Renders one sequence of `frames` frames; the same seed gives the same frames.
ThermalSequence MakeThermalSequence(ThermalCondition condition, std::uint64_t seed = 1,
                                    int frames = 120);

}  // namespace pptrack
