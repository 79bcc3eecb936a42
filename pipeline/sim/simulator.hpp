#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/frame.hpp"
#include "pipeline/ground_truth.hpp"
#include "pipeline/sim/scenario.hpp"
#include "pipeline/sim/sim_render.hpp"
#include "pipeline/source.hpp"

namespace pptrack {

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

/// @brief The simulator as a frame source (`sim:` inputs): each frame's ground truth, and
/// velocity commands driven into the simulated robot (closed loop).
class SimulatorSource final : public FrameSource {
 public:
  /// @brief `stall_at` >= 0: the source stops delivering for 60 s at that frame (fault injection).
  explicit SimulatorSource(std::unique_ptr<Simulator> sim, int stall_at = -1);
  Status Next(Frame* frame, std::string* error) override;
  const std::vector<GroundTruth>* truth() const override { return &truth_; }
  bool Drive(double v, double w) override;
  std::optional<std::size_t> size() const override { return std::size_t(sim_->frames()); }
  std::string NextName() const override { return "sim:" + sim_->scenario().name; }
  const Simulator& simulator() const { return *sim_; }

 private:
  std::unique_ptr<Simulator> sim_;
  std::vector<GroundTruth> truth_;
  int stall_at_ = -1, next_ = 0;
};

/// @brief "sim:NAME?seed=N&frames=M&real=PATH&stall=K" → name and options; false + *error
/// otherwise.
bool ParseSimSpec(const std::string& spec, std::string* name, SimOptions* options,
                  std::string* error);

}  // namespace pptrack
