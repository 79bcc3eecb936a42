#pragma once
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "mapping/controller.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/thinned_series.hpp"

namespace pptrack {

/// @brief Settings of mapping + planning + control.
struct NavigationConfig {
  OccupancyConfig map;
  TraversabilityConfig traversability;
  ControlConfig control;
  /// The map takes every this-many-th frame: ray casting a VGA frame costs more than detecting
  /// people in it, and the room changes slower than the people. Fewer map frames cost less but
  /// lag the map, and the robot then follows less closely (docs/BENCHMARKS.md).
  int map_every = 5;
  /// Each map frame's insertion is spread over the map_every frames until the next one, so no
  /// frame pays a whole ray cast (the map is the same once the scan is in); false: at once.
  /// The last frame of the cycle projects the floor grid from the completed map and inserts
  /// nothing (spread_steps()); plans see the new grid from that frame on either way.
  bool map_spread = true;
  /// The frames a spread insertion takes: all of a map cycle but its last, which is the floor
  /// grid's (1 when every frame is a map frame).
  int spread_steps() const { return map_every > 1 ? map_every - 1 : 1; }
  /// 1: everything on the caller's thread (the reference figure). 2 or more: each map frame is
  /// inserted whole on a thread of its own while the next frames are processed, and taken in in
  /// the frame in which the spread insertion would be complete: the same map in every frame, so
  /// the same plans and commands, as with one thread and map_spread.
  int threads = 1;
  int replan_every = 10;  ///< search / go-to paths are planned again this often [frames]
  /// The stop check: the stopping distance at full speed plus this must be clear [m].
  float stop_margin_m = 0.15f;
  /// A search point is looked at from this far, not driven to: a camera 1 m up with a 49°
  /// vertical field of view sees a whole person (what a lost target's recovery needs: §4.2 ③,
  /// colour and HOG) only from about 2.2 m on [m].
  float search_view_distance_m = 2.5f;
  bool IsValid(std::string* error) const;
};

/// @brief What the navigation did with one frame.
struct NavigationStep {
  Command command;
  BasePose robot;
  Plan plan;                 ///< the path being driven (empty when none)
  bool map_updated = false;  ///< this frame went into the map, or a part of a pending scan did
  double map_ms = 0;         ///< time spent on the map in this frame
  double grid_ms = 0;        ///< time spent projecting and inflating the floor grid
};

/// @brief The robot's map and motion: OctoMap from the filtered clouds (people left out), the
/// floor grid, BFS plans and velocity commands — follow the target while it is seen, drive to the
/// search points while it is lost (robot-person-tracking.txt §5), go to a given place (hand-off,
/// cooperative-surveillance.txt §3.2), stop otherwise. The world frame is the tracking's: z up,
/// floor at z = 0.
class Navigator {
 public:
  explicit Navigator(const NavigationConfig& config);
  /// @brief nullptr + *error for a bad config.
  static std::unique_ptr<Navigator> Create(const NavigationConfig& config, std::string* error);

  NavigationStep Step(const TrackingResult& tracking);
  /// @brief Drive to this place (world floor) until reached or the target is seen.
  void GoTo(const Eigen::Vector2f& goal) { goto_ = goal; }

  const OccupancyMap& map() const { return map_; }
  /// @brief Completes a spread insertion still pending (before the map is saved).
  void FinishMap();
  /// @brief The traversable grid of the current map (projected when the map changed).
  const BoolGrid& Traversability();
  const Grid2D& Floor();
  /// @brief The robot's and the target's floor positions, evenly thinned on long runs.
  const std::vector<Eigen::Vector2f>& robot_path() const { return robot_path_.items(); }
  const std::vector<Eigen::Vector2f>& target_path() const { return target_path_.items(); }
  const Plan& plan() const { return plan_; }
  /// @brief Whether the robot may move `distance` metres forward (+) or backward (−) in a
  /// straight line without touching an obstacle or entering unknown space.
  bool ClearAhead(const BasePose& robot, float distance);

 private:
  NavigationConfig config_;
  OccupancyMap map_;
  Controller controller_;
  Grid2D floor_;
  BoolGrid free_;  // for planning: inflated by radius + clearance, unknown as configured
  BoolGrid safe_;  // for the stop check: inflated by the radius, unknown blocked
  bool stale_ = true;
  double grid_ms_ = 0;
  int frames_ = 0;
  /// Whether plan_ is for `mode` and young enough to keep driving.
  bool Stale(DriveMode mode) const {
    return plan_for_ != mode || plan_age_ >= config_.replan_every;
  }
  void Planned(DriveMode mode) { plan_for_ = mode, plan_age_ = 0; }
  Plan plan_;
  DriveMode plan_for_ = DriveMode::kStop;  // what plan_ leads to (kStop: nothing)
  int plan_age_ = 0;
  int search_index_ = 0;  // the search point being driven to
  std::vector<Eigen::Vector2f> search_;
  std::optional<Eigen::Vector2f> goto_;
  ThinnedSeries<Eigen::Vector2f> robot_path_, target_path_;
  std::future<void> insertion_;  // the map insertion running on its own thread (threads >= 2)
  bool Inserting() const { return insertion_.valid(); }
  int insertion_due_ = 0;   // the frame in which it is waited for, or the spread one's grid due
  bool grid_due_ = false;   // a spread insertion's grid is projected in frame insertion_due_
  void CollectInsertion();  // waits for it, then marks the grid stale
  // The phases of Step: the map, then one handler per drive mode.
  void UpdateMap(const TrackingResult& r, NavigationStep* out);
  Command FollowTarget(double t, const BasePose& robot, const TrackReport& target);
  /// §5: the search points in their order, the first reachable one first.
  Command Search(double t, const BasePose& robot, const std::vector<Eigen::Vector2f>& points);
  Command GoToPlace(double t, const BasePose& robot);
};

/// @brief The robot base's pose on the floor from the camera's: its position under the camera,
/// heading along the optical axis.
BasePose BaseFromCamera(const Eigen::Isometry3f& T_world_camera);

}  // namespace pptrack
