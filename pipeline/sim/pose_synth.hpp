#pragma once
/// @file Labelled thermal silhouettes of the thesis's gestural poses (thermal-tracking.txt §3.2,
/// Fig. 9), made by the project for training and testing pose recognition.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "people/camera.hpp"
#include "pipeline/sim/thermal_synth.hpp"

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

/// @brief A labelled set `train-poses` reads: `dir`/<pose>/personP_repRR.png for each pose,
/// `people` builds and `reps` repetitions (seeds seed·1000 + r); *written counts the images.
bool WritePoseSet(const std::string& dir, const std::vector<BodyPose>& poses, int people, int reps,
                  std::uint64_t seed, int* written, std::string* error);

/// @brief A build's proportions [px].
struct PersonBuild {
  float height = 0, shoulders = 0, arm = 0, thick = 0;
};
/// @brief Build `person` (0–4) scaled by `size`.
PersonBuild MakeBuild(int person, float size = 1);

/// @brief Draws a person standing on `feet` into a CV_32F image: head, torso, legs, and arms at
/// the given angles from straight up [deg] (left: the person's left, on the image's right),
/// leaned by lean_deg about the feet, at grey `body`.
void DrawPosedPerson(cv::Mat* img, cv::Point2f feet, const PersonBuild& build, float left_deg,
                     float right_deg, float lean_deg, float body);

/// @brief The lock-on flow's scene (Fig. 3): three people; for the first fifth of the frames B
/// shows "T" and C shows "Y" while A walks by with the arms down; then all walk. `truth` is B,
/// `other` is C. 320 × 240, 8-bit.
ThermalSequence MakeLockOnSequence(std::uint64_t seed = 1, int frames = 60);

}  // namespace pptrack
