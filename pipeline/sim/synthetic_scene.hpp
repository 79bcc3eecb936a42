#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "filters/cloud.hpp"
#include "people/camera.hpp"
#include "pipeline/frame.hpp"

namespace pptrack {

/// @brief A person standing on the floor, in the world frame (X right, Y up, Z forward; origin on
/// the floor below the camera).
struct SyntheticPerson {
  float x_m = 0, z_m = 3;  ///< floor position [m]
  float height_m = 1.75f;  ///< top of the head above the floor [m]
  std::array<std::uint8_t, 3> shirt{200, 40, 40}, trousers{40, 40, 120}, skin{220, 180, 150};
};

/// @brief An axis-aligned box standing on the floor (furniture, clutter).
struct SyntheticBox {
  float x_m = 0, z_m = 4, width_m = 0.8f, depth_m = 0.6f, height_m = 0.8f;  ///< centre, size [m]
  std::array<std::uint8_t, 3> color{120, 90, 60};
};

/// @brief A floor, a back wall, boxes and people seen by one pinhole RGB-D camera.
struct SyntheticSceneConfig {
  CameraIntrinsics intrinsics;    ///< 640×480 Kinect by default
  float camera_height_m = 1.1f;   ///< above the floor [m]
  float camera_pitch_deg = 0.0f;  ///< looking down by this much [deg]
  float camera_roll_deg = 0.0f;   ///< rolled about the optical axis [deg]
  float wall_distance_m = 7.0f;   ///< back wall at Z = this [m]; <= 0: no wall
  float max_range_m = 8.0f;       ///< no return beyond [m] (NaN point, colour kept)
  float noise_coeff = 1.4e-3f;    ///< depth σ = coeff·z² [m] (Khoshelham & Elberink 2012)
  std::uint32_t seed = 1;         ///< noise seed
  std::vector<SyntheticPerson> people;
  std::vector<SyntheticBox> boxes;
};

/// @brief The built-in default scene: five people (two shoulder to shoulder) and a box.
SyntheticSceneConfig DefaultSyntheticScene();

/// @brief Ray-casts the scene (with the simulator's renderer and sensor model) into an organized
/// XYZRGBA cloud in the camera frame.
Cloud RenderSyntheticScene(const SyntheticSceneConfig& scene);

/// @brief The built-in scene (DefaultSyntheticScene) seen with `intrinsics`, as a frame with its
/// colour image (`pptrack detect` without an input, `pptrack sample`).
Frame SyntheticSceneFrame(const CameraIntrinsics& intrinsics);

}  // namespace pptrack
