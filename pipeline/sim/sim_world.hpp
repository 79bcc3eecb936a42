#pragma once
/// @file What the simulator renders: a z-up world (x, y on the floor [m]), boxes, people, a
/// Kinect-like sensor.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "people/camera.hpp"

namespace pptrack {

using Rgb = std::array<std::uint8_t, 3>;

/// @brief Clothing colours per body part.
struct Appearance {
  Rgb shirt{200, 40, 40}, trousers{40, 40, 120}, skin{220, 180, 150}, hair{50, 35, 25};
};

/// @brief Points of a real person (camera-frame colours), in a person frame: origin on the floor
/// below the person, z up, x towards the camera that recorded them [m].
struct PointModel {
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgb> colors;
  float height_m = 0;
  float spacing_m = 0.005f;  ///< typical distance between neighbouring points
};

/// @brief One person at one instant.
struct SimPerson {
  int id = 0;
  Eigen::Vector2f position{0, 0};  ///< on the floor, world frame [m]
  float yaw = 0;                   ///< facing direction [rad], world frame
  float height_m = 1.75f;          ///< top of the head [m]
  float swing_rad = 0;             ///< leg swing now (+: left leg forward); arms swing opposite
  Appearance look;
  std::shared_ptr<const PointModel> model;  ///< when set, drawn as these points instead
};

/// @brief An axis-aligned box: walls, furniture.
struct SimBox {
  Eigen::Vector3f min{0, 0, 0}, max{1, 1, 1};  ///< world frame [m]
  Rgb color{120, 90, 60};
};

/// @brief The sensor: pinhole RGB-D camera with Kinect-like depth errors.
struct SensorModel {
  CameraIntrinsics intrinsics;      ///< 640×480, fx = fy = 525 by default
  float max_range_m = 8.0f;         ///< no depth beyond [m]
  float noise_coeff = 1.4e-3f;      ///< σ_z = coeff·z² [m] (Khoshelham & Elberink 2012)
  float disparity_factor = 315.0f;  ///< depth quantised to k / round(k / z) (f·b·8: 525 px, 7.5 cm,
                                    ///< 1/8 px disparity); 0 = off
  float max_incidence_deg = 84.0f;  ///< no depth where the ray meets the surface more obliquely
};

/// @brief Global lighting applied to RGB only.
struct Lighting {
  float gain = 1.0f;                       ///< overall brightness factor
  Eigen::Vector3f cast{1.0f, 1.0f, 1.0f};  ///< per-channel factor (colour cast)
};

/// @brief Everything visible at one instant.
struct SimWorld {
  std::vector<SimBox> boxes;
  std::vector<SimPerson> people;
  bool floor_tiles = true;  ///< checker floor (texture for the colour stages)
  Lighting lighting;
};

}  // namespace pptrack
