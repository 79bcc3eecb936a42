#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/frame.hpp"
#include "pipeline/scenario.hpp"
#include "pipeline/sim_render.hpp"

namespace pptrack {

/// @brief Ground truth of one person in one frame.
struct GroundTruth {
  int frame = 0;
  double t = 0;              ///< [s]
  int id = 0;                ///< 0 = the target
  Eigen::Vector2f position;  ///< world floor position [m]
  float height_m = 0;
  float visible_fraction = 0;      ///< visible pixels / pixels it would cover alone
  bool has_box = false;            ///< false when no pixel of it is visible
  int u = 0, v = 0, w = 0, h = 0;  ///< bounding box of its visible pixels [px]
};

/// @brief Options of a simulated run.
struct SimOptions {
  std::uint32_t seed = 1;
  int frames = 0;           ///< 0 = the scenario's own length
  std::string real_people;  ///< five_people.pcd: draw its people instead of procedural ones
  /// Fault injection: the source stops delivering at this frame (for 60 s), like a sensor whose
  /// driver hung — to try `track --stall-timeout`. −1: never.
  int stall_at = -1;
  int people = 0;             ///< crowd / soak: this many people (1..40); 0: the scenario's six
  int width = 0, height = 0;  ///< sensor resolution (intrinsics scaled from 640×480); 0: 640×480
};

/// @brief Renders a scenario frame by frame, from the robot's scripted path or, once
/// `SetVelocity` has been called, from velocity commands (closed loop, differential drive).
class Simulator {
 public:
  /// @brief nullptr + *error (listing valid names) for an unknown scenario or bad options.
  static std::unique_ptr<Simulator> Create(const std::string& scenario, const SimOptions& options,
                                           std::string* error);

  int frames() const { return frames_; }
  const Scenario& scenario() const { return scenario_; }
  /// @brief Renders the next frame (with T_world_camera) and its ground truth; false at the end.
  bool Next(Frame* frame, std::vector<GroundTruth>* truth);
  /// @brief The next call to Next renders frame k (scripted runs only; false in closed loop or
  /// out of range).
  bool Seek(int k);
  /// @brief From now on the robot drives with these commands: v [m/s] forward, w [rad/s].
  void SetVelocity(double v, double w);
  /// @brief The robot base pose of the last rendered frame.
  Eigen::Isometry3f T_world_base() const { return T_world_base_; }

 private:
  Scenario scenario_;
  int frames_ = 0;
  int next_ = 0;
  bool closed_loop_ = false;
  double v_ = 0, w_ = 0;
  Eigen::Vector3f base_{0, 0, 0};  // x, y, yaw of the closed-loop robot
  Eigen::Isometry3f T_world_base_ = Eigen::Isometry3f::Identity();
  std::vector<std::shared_ptr<const PointModel>> models_;
  SimRenderer renderer_;
};

/// @brief "sim:NAME?seed=N&frames=M&real=PATH&stall=K" → name and options; false + *error
/// otherwise.
bool ParseSimSpec(const std::string& spec, std::string* name, SimOptions* options,
                  std::string* error);

/// @brief gt.csv: the header, and one row (the box fields empty when nothing is visible).
std::string GroundTruthCsvHeader();
std::string GroundTruthCsvRow(const GroundTruth& g);

/// @brief TUM trajectory line `t tx ty tz qx qy qz qw`.
std::string TumPoseLine(double t, const Eigen::Isometry3f& T);
/// @brief Reads a TUM trajectory file (comments with '#'); false + *error naming the line.
bool ReadTumPoses(const std::string& path, std::vector<std::pair<double, Eigen::Isometry3f>>* poses,
                  std::string* error);

}  // namespace pptrack
