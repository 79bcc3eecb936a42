#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/sim/sim_world.hpp"

namespace pptrack {

/// @brief A point to walk to, at `speed_mps`, then wait `pause_s` there.
struct Waypoint {
  Eigen::Vector2f p{0, 0};  ///< world floor position [m]
  float speed_mps = 0.7f;   ///< speed on the way here [m/s] (ignored for the first point)
  float pause_s = 0.0f;     ///< wait here on arrival [s]
};

/// @brief A walk along waypoints; before `start_s` the walker stands at the first point.
struct Track {
  std::vector<Waypoint> points;
  float start_s = 0.0f;
};

/// @brief Where a walker is at one instant.
struct WalkState {
  Eigen::Vector2f position{0, 0};
  float yaw = 0;       ///< facing (direction of the current or last segment) [rad]
  float speed = 0;     ///< [m/s]
  float distance = 0;  ///< walked so far [m] (drives the gait)
};

/// @brief The state of `track` at time t [s].
WalkState EvaluateTrack(const Track& track, double t);
/// @brief Time at which `track` reaches point i (the end of its pause excluded) [s].
double ArrivalTime(const Track& track, std::size_t i);

/// @brief A scripted person: id 0 is the target.
struct ScriptedPerson {
  int id = 0;
  float height_m = 1.75f;
  Appearance look;
  Track track;
  int real_model = -1;  ///< index of a real person cut-out to draw instead, -1 = procedural
};

/// @brief Global lighting at a time [s]; piecewise linear between keys.
struct LightingKey {
  double t = 0;
  Lighting lighting;
};

/// @brief A complete, seeded scenario: static geometry, people, robot, sensor, lighting.
struct Scenario {
  std::string name;
  std::uint32_t seed = 1;
  double fps = 30.0;
  int frames = 300;
  std::vector<SimBox> boxes;           ///< walls and furniture
  std::vector<ScriptedPerson> people;  ///< people[0] is the target
  Track robot;                         ///< the robot base's scripted path
  float camera_height_m = 1.0f;        ///< optical centre above the floor [m]
  float camera_pitch_rad = 0.0f;       ///< looking down [rad]
  SensorModel sensor;
  std::vector<LightingKey> lighting;  ///< empty: constant default lighting
  /// `crowd` / `soak`: how many people walk (6; `bench clustering` asks for 1 to 30). More than
  /// six spread over the whole room.
  int crowd_people = 6;

  Lighting LightingAt(double t) const;
  /// @brief People (posed, walking) and lighting at time t.
  SimWorld WorldAt(double t) const;
};

/// @brief normal, lighting, occlusion, interference, loss, crowd.
const std::vector<std::string>& ScenarioNames();

/// @brief The scenario's world as JSON (scene.json of `pptrack simulate`): boxes, camera,
/// intrinsics, the number of people; indented by 2.
std::string ScenarioJson(const Scenario& scenario);

/// @brief The scenario `name` with `seed`; false + *error (listing the valid names) otherwise.
bool MakeScenario(const std::string& name, std::uint32_t seed, Scenario* scenario,
                  std::string* error, int crowd_people = 6);

}  // namespace pptrack
