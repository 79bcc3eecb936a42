#pragma once
/// @file Labelled thermal silhouettes of the thesis's gestural poses (thermal-tracking.txt §3.2,
/// Fig. 9), made by the project for training and testing pose recognition.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "people/camera.hpp"

namespace pptrack {

/// @brief The poses of Fig. 9, and arms down (a person showing no known pose).
enum class BodyPose { kY, kT, kLeftArmRaised, kArmsDown };

/// @brief "Y", "T", "left_arm_raised", "arms_down" (the folder names of `thermal synth-poses`).
const char* PoseName(BodyPose pose);

/// @brief One rendered frame: a warm person at `pose` on a cooler ground, 320 × 240, 8-bit.
struct PoseFrame {
  cv::Mat grey;
  ImageBox box;  ///< the person, arms included
};

/// @brief Person `person` (0–4: five builds — height, shoulders, arm length and thickness) at
/// `pose`; `seed` varies the repetition: arm angles ±7°, lean ±3°, size ±6 %, place, noise.
PoseFrame RenderPose(BodyPose pose, int person, std::uint64_t seed);

}  // namespace pptrack
