#pragma once
#include <cstdint>
#include <vector>

#include "filters/cloud.hpp"
#include "pipeline/sim/sim_world.hpp"

namespace pptrack {

/// @brief How much of each person the camera saw.
struct PersonPixels {
  int id = 0;
  int visible = 0;  ///< pixels where this person is the nearest surface
  int total = 0;    ///< pixels this person covers with nothing else in the world
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  ///< bounding box of the visible pixels (inclusive)
  float VisibleFraction() const { return total ? float(visible) / float(total) : 0.0f; }
};

/// @brief One rendered frame.
struct SimRender {
  Cloud cloud;                       ///< organized, camera (optical) frame; NaN where no depth
  std::vector<std::int16_t> labels;  ///< per pixel: index into world.people, -1 = not a person
  std::vector<PersonPixels> people;  ///< in the order of world.people
};

/// @brief Optical frame of a camera on a robot base: base x forward, z up; camera `height_m` above
/// the floor, pitched down by `pitch_rad` and rolled by `roll_rad` about its optical axis.
Eigen::Isometry3f CameraOnBase(const Eigen::Isometry3f& T_world_base, float height_m,
                               float pitch_rad, float roll_rad = 0.0f);

/// @brief Ray-casts worlds into organized clouds, keeping its scratch memory between frames.
class SimRenderer {
 public:
  /// @brief The world seen from `T_world_camera`; `noise_seed` makes the depth noise reproducible.
  SimRender Render(const SimWorld& world, const SensorModel& sensor,
                   const Eigen::Isometry3f& T_world_camera, std::uint64_t noise_seed);

 private:
  std::vector<float> depth_, shade_;
  std::vector<char> valid_;
  std::vector<Rgb> color_;
  std::vector<std::int16_t> stamp_;
};

/// @brief One-off `SimRenderer().Render(...)`.
SimRender RenderWorld(const SimWorld& world, const SensorModel& sensor,
                      const Eigen::Isometry3f& T_world_camera, std::uint64_t noise_seed);

}  // namespace pptrack
