#pragma once
#include <Eigen/Core>
#include <string>

#include "mapping/bfs.hpp"
#include "mapping/grid.hpp"

namespace pptrack {

/// @brief Why the robot moves.
enum class DriveMode { kFollow, kSearch, kGoto, kStop };
const char* ToString(DriveMode m);

/// @brief The robot base on the floor of the world frame.
struct BasePose {
  Eigen::Vector2f position{0, 0};
  float yaw = 0;  ///< heading [rad]
};

/// @brief Settings of the velocity controller.
struct ControlConfig {
  /// Kept from the target, as robot-person-tracking.txt §6.1 keeps it. From 0.8 m a camera 1 m up
  /// sees only the middle of a person: the detector reports such views as partial (cut by the
  /// image's top edge) and they keep the track (docs/BENCHMARKS.md) [m].
  float follow_distance_m = 0.8f;
  /// Action threshold α (cooperative-surveillance.txt §3.3): a turn or a move changes only after
  /// this many consecutive frames judge the same.
  int action_frames = 3;
  float v_max = 1.0f;               ///< [m/s]
  float w_max = 1.2f;               ///< [rad/s]
  float a_max = 0.8f;               ///< linear acceleration limit [m/s²]
  float dw_max = 3.0f;              ///< angular acceleration limit [rad/s²]
  float k_v = 1.0f, k_w = 2.0f;     ///< proportional gains on distance [1/s] and bearing [1/s]
  float turn_deadband_rad = 0.08f;  ///< |bearing| below this: the judgement is "no turn"
  float move_deadband_m = 0.1f;     ///< |distance error| below this: "no move"
  float turn_in_place_rad = 1.0f;   ///< a waypoint further off than this: turn before moving
  float lookahead_m = 0.5f;         ///< driving a path: steer at the point this far along it
  float goal_reached_m = 0.25f;     ///< a path's goal counts as reached this close
  bool IsValid(std::string* error) const;
};

/// @brief A velocity command, as the robot interface receives it.
struct Command {
  double t = 0;
  float v = 0, w = 0;  ///< forward [m/s], turn rate [rad/s] (counter-clockwise positive)
  DriveMode mode = DriveMode::kStop;
  std::string reason;
};

/// @brief The point `distance` from the target on the line from the target to the robot.
Eigen::Vector2f FollowGoal(const Eigen::Vector2f& target, const Eigen::Vector2f& robot,
                           float distance);

/// @brief Turns judgements into smooth (v, ω): proportional set-points, gated by the action
/// threshold, then limited in speed and acceleration.
class Controller {
 public:
  explicit Controller(const ControlConfig& config) : config_(config) {}
  /// @brief Keep the target centred (turn) and at the follow distance (forward / backward).
  /// With a `path` to the follow goal (an obstacle in between), steer along it instead.
  /// `target_velocity` (world, from the track) feeds forward: the robot matches the target's
  /// speed along the line of sight instead of lagging by speed / k_v.
  Command Follow(double t, const BasePose& robot, const Eigen::Vector2f& target,
                 const Eigen::Vector2f& target_velocity = Eigen::Vector2f::Zero(),
                 const Plan* path = nullptr);
  /// @brief Drive along a planned path (search, go-to); stops at its end.
  Command Drive(double t, const BasePose& robot, const Plan& path, DriveMode mode,
                const std::string& reason);
  /// @brief Turn in place towards `point`; *facing is set when the bearing is within
  /// 2 × turn_deadband (then the turn stops).
  Command Face(double t, const BasePose& robot, const Eigen::Vector2f& point, DriveMode mode,
               const std::string& reason, bool* facing);
  /// @brief Decelerate to a stop (within the acceleration limits).
  Command Stop(double t, const std::string& reason);
  /// @brief For the next command only: no motion forward / backward (an obstacle or unknown
  /// space within the stopping distance). A blocked direction stops at once, past the
  /// acceleration limit: a collision costs more than a jerk.
  void Block(bool forward, bool backward) { block_fwd_ = forward, block_back_ = backward; }
  /// @brief Whether the path's goal is within goal_reached_m.
  bool Reached(const BasePose& robot, const Plan& path) const;

 private:
  /// The action threshold on one axis: the action follows the judgement after α agreeing frames.
  struct Axis {
    int judgement = 0, count = 0, action = 0;
    int Judge(int j, int alpha);
  };
  Command Shape(double t, float v_set, float w_set, int move_judgement, int turn_judgement,
                DriveMode mode, const std::string& reason);
  ControlConfig config_;
  Axis move_, turn_;
  float v_ = 0, w_ = 0;
  double last_t_ = -1;
  bool block_fwd_ = false, block_back_ = false;
};

/// @brief The grid of the stop check: occupied cells inflated by the robot's radius only (no
/// path clearance), unknown cells blocked.
BoolGrid BodyGrid(const Grid2D& floor, const TraversabilityConfig& traversability);

/// @brief Whether the robot may move `distance` metres forward (+) or backward (−) in a straight
/// line on `body` (BodyGrid) without touching an obstacle or entering unknown space; the cell it
/// stands in does not count, and with no grid nothing is known to be clear. The one stop check
/// of the RGB-D robot's Navigator and the surveillance robot.
bool ClearAhead(const BoolGrid& body, const BasePose& robot, float distance);

}  // namespace pptrack
