#pragma once
/// @file Cooperative surveillance end to end (cooperative-surveillance.txt §2–§3) in the
/// simulator: a fixed camera in a room's corner, two people with tags and one intruder, a
/// partition the camera cannot see behind. The three roles — camera, control centre, robot — are
/// classes of their own, so that one process (`pptrack surveil`) or three talking over MQTT
/// (`pptrack fixedcam | centre | robot`) run the same code.
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mapping/bfs.hpp"
#include "mapping/controller.hpp"
#include "people/colour_target.hpp"
#include "pipeline/files.hpp"
#include "pipeline/plugins/fixed_camera.hpp"
#include "pipeline/sim/scenario.hpp"
#include "pipeline/sim/sim_render.hpp"
#include "pipeline/surveil/surveillance.hpp"

namespace pptrack {

/// @brief The room, its people, the fixed camera and the robot of one seeded trial.
struct SurveilScene {
  std::uint32_t seed = 1;
  double fps = 10;                ///< every role runs at this rate [frames/s]
  int frames = 450;               ///< the trial's length
  Scenario world;                 ///< boxes and people; people[0] is the intruder
  std::vector<std::string> tags;  ///< per person: its tag, "" for the intruder
  Eigen::Isometry3f T_world_fixed = Eigen::Isometry3f::Identity();  ///< the corner camera
  SensorModel fixed_sensor;
  /// Image ↔ floor pairs as a person would click them on floor markers (±1 px).
  CameraCalibration calibration;
  Grid2D floor;  ///< the building's floor plan (walls occupied), the robot's map
  BasePose robot_start;
  SensorModel robot_sensor;
  float robot_camera_height_m = 1.0f;
  float tag_noise_m = 0.25f;  ///< σ of each tag fix
  double tag_period_s = 0.5;  ///< one fix per tag this often
};

/// @brief Builds trial `seed`: people's looks, walks and the robot's start vary with it.
SurveilScene MakeSurveilScene(std::uint32_t seed);

/// @brief The tag stream of the scene's authorised people (seeded noise), times ascending.
std::vector<TagFix> SceneTagStream(const SurveilScene& scene);

/// @brief The fixed camera of the scene: renders its view at time t (8-bit BGR); `intruder`
/// gets the intruder's pixels in it (the truth of whether the camera can see it).
cv::Mat RenderFixedCamera(const SurveilScene& scene, double t, bool empty_room = false,
                          PersonPixels* intruder = nullptr);

/// @brief One fixed camera's branch: MOG2 blobs → contact points on the map (the homography)
/// and each blob's colour model (Eq. 4: Epanechnikov-weighted over the ellipse of the blob's
/// box, the segmented pixels only).
class CameraStation {
 public:
  CameraStation(const CameraCalibration& calibration, const BlobConfig& config);
  /// @brief The sightings of the next frame; false + *error for a frame the plugin refuses.
  bool Process(double t, const cv::Mat& bgr, std::vector<CameraSighting>* sightings,
               std::string* error);
  const std::string& name() const { return name_; }
  /// @brief The background model's start: `frames` views of the empty room, `period_s` apart
  /// from `start_s` on, before the trial's t = 0 (its MOG2 would otherwise take the first people
  /// for background). False + *error as Process.
  bool WatchEmptyRoom(const SurveilScene& scene, std::string* error, int frames = 30,
                      double start_s = -3.0, double period_s = 0.1);

 private:
  std::string name_;
  FixedCameraPlugin plugin_;
};

struct CentreConfig {
  float merge_radius_m = 0.7f;  ///< sightings of different cameras this close are one person
  float tag_radius_m = 1.0f;    ///< R of §2.3: no tag this close → intruder
  double tag_max_age_s = 1.5;   ///< older tag fixes are ignored
  int confirm_frames = 5;       ///< an intruder is handed off after this many frames in a row
  float gate_m = 1.0f;          ///< ... each within this of the last
  float walk_speed = 1.5f;      ///< the gate grows by this while the candidate is unseen [m/s]
  float max_gate_m = 3.0f;      ///< beyond this the gate is dropped: colour alone decides
  /// A sighting continues the candidate only when its colour model is this close (B, Eq. 5) to
  /// the candidate's model or its last sighting's: a tagged person whose fix strayed is not
  /// taken for the intruder.
  float max_model_distance = 0.5f;
  /// The same once the position gate is dropped: anyone anywhere might be taken, so the colours
  /// must agree more closely.
  float reacquire_model_distance = 0.5f;
  double resend_s = 1.0;    ///< while seen: a fresh hand-off this often
  double lost_s = 0.5;      ///< unseen this long: the last sighting is handed off, once
  float model_rate = 0.3f;  ///< the model blends each new sighting at this rate
  /// Only blobs at least this tall for their width update the model: wider ones are people
  /// merged in the camera's view, whose colours are not the intruder's alone.
  float min_model_aspect = 2.0f;
  bool IsValid(std::string* error) const;
};

/// @brief The control centre: merges the cameras' sightings, identifies people by their tags,
/// follows the intruder candidate, and decides when to hand off.
class ControlCentre {
 public:
  explicit ControlCentre(const CentreConfig& config) : config_(config) {}
  /// @brief One instant: every camera's sightings and the tags known by then. A hand-off
  /// when one is due.
  std::optional<HandOff> Update(double t, const std::vector<CameraSighting>& sightings,
                                const std::vector<TagFix>& tags);
  bool confirmed() const { return confirmed_; }

 private:
  CentreConfig config_;
  bool have_ = false, confirmed_ = false, lost_sent_ = false, model_clean_ = false;
  int run_ = 0;
  double last_seen_ = -1, last_sent_ = -1e9;
  HandOff last_;
  // The candidate's last sighting's model: the colour gate also accepts a sighting like it, so
  // that a model begun on people merged in the view does not lock the intruder out.
  ColorHistogram last_sighting_;
};

struct RobotConfig {
  double frame_s = 0.1;    ///< the robot's frame period (the scene's 10 frames/s) [s]
  int replan_frames = 20;  ///< going to a viewing location: replanned this often [frames]
  TraversabilityConfig traversability;
  ControlConfig control;
  /// Found only below B = 0.35: between the intruder's own match and the best stretch of wall
  /// or floor in the trials (docs/BENCHMARKS.md).
  StochasticSearchConfig search = [] {
    StochasticSearchConfig c;
    c.max_distance = 0.35f;
    return c;
  }();
  ColourFilterConfig filter;
  MotionDeciderConfig decider;
  float view_min_m = 2.0f, view_max_m = 3.0f;  ///< a viewing location is this far from the goal
  /// A viewing location must see this much of the disc around the goal (where the person may
  /// have walked since) as the best candidate does.
  float view_radius_m = 2.5f;
  float view_coverage = 0.8f;
  int scan_after_frames = 15;    ///< not found from the viewing location: turn and look around
  float scan_rate = 1.0f;        ///< [rad/s]; after a whole turn the next viewing location is tried
  int reference_frames = 5;      ///< the target's reference height: the filter's first frames
  float close_fraction = 0.75f;  ///< a target taller than this × the image: never forward
  /// The robot's camera (level, this high): a box whose feet are in the image has a floor
  /// position, which must agree with the hand-off's — a search result further than
  /// `accept_m` (+ walking since the hand-off) is not the intruder; nor is the person being
  /// followed when `mismatch_frames` fresh hand-offs in a row put the intruder elsewhere.
  CameraIntrinsics camera{262.5f, 262.5f, 159.5f, 119.5f, 320, 240};
  float camera_height_m = 1.0f;
  float accept_m = 1.5f;
  float walk_speed = 1.0f;  ///< [m/s]
  double fresh_s = 1.5;     ///< a hand-off younger than this shows where the intruder is
  int mismatch_frames = 5;
  /// A target matching the model better than this (B; above the intruder's own match in the
  /// trials, docs/BENCHMARKS.md) is kept whatever the hand-offs say.
  float trusted_distance = 0.25f;
  float lost_distance = 0.35f;  ///< the filter's B above this for `lost_frames`: search again
  int lost_frames = 10;
  float turn_rate = 0.6f;      ///< [rad/s] of a turn decision
  float forward_speed = 0.7f;  ///< [m/s] of a forward decision
  float back_speed = 0.3f;
  bool IsValid(std::string* error) const;
};

/// @brief The robot's phase.
enum class RobotPhase { kIdle, kGoing, kFacing, kSearching, kFollowing };
const char* RobotPhaseName(RobotPhase p);

/// @brief What the robot did in one frame.
struct RobotStep {
  RobotPhase phase = RobotPhase::kIdle;
  float v = 0, w = 0;              ///< the command [m/s], [rad/s]
  bool found_now = false;          ///< the search found the target in this frame
  std::optional<ImageBox> target;  ///< where it sees the target (searching: the found box)
  std::optional<Eigen::Vector2f> target_xy;  ///< its floor position, when its feet are in view
  int rejected = 0;            ///< search results refused this frame (too far from the hand-off)
  double distance = 1;         ///< the target's Bhattacharyya distance to the model (Eq. 5)
  Eigen::Vector2f goal{0, 0};  ///< the viewing location being driven to
};

/// @brief The robot of §3: BFS to a place that sees the hand-off position, the stochastic
/// search there, then the colour particle filter and α-gated turn / forward / back.
class SurveilRobot {
 public:
  /// @brief `floor`: the building's plan; *error for a bad config.
  static std::unique_ptr<SurveilRobot> Create(const RobotConfig& config, const Grid2D& floor,
                                              std::uint32_t seed, std::string* error);
  /// @brief A hand-off arrived; a newer one replaces the goal unless the target is in hand.
  void Receive(const HandOff& h);
  RobotStep Step(double t, const BasePose& pose, const RgbImage& image);
  RobotPhase phase() const { return phase_; }
  const Plan& plan() const { return plan_; }
  const BoolGrid& traversable() const { return free_; }
  /// @brief A free place `view_min..view_max` from `target` with a clear line of sight to it
  /// and to most of the disc of `view_radius` around it (≥ view_coverage × the best place's),
  /// not within 1 m of an `excluded` place, with the shortest BFS path from `from`; false
  /// when there is none.
  bool ViewingLocation(const Eigen::Vector2f& from, const Eigen::Vector2f& target,
                       const std::vector<Eigen::Vector2f>& excluded, Eigen::Vector2f* place,
                       Plan* plan) const;

 private:
  SurveilRobot(const RobotConfig& config, const Grid2D& floor, std::uint32_t seed);
  // One handler per phase (Step runs the search in the frame the robot comes to face the
  // hand-off, and the filter from the frame after the find).
  Command Going(double t, const BasePose& pose);
  Command Facing(double t, const BasePose& pose);
  /// §3.2 until found; after scan_after_frames the robot turns on the spot, and after a whole
  /// turn it goes on to the next viewing location.
  Command Searching(double t, const BasePose& pose, const RgbImage& image, RobotStep* out);
  /// §3.3: the filter's estimate, then the α-gated decision.
  Command Following(double t, const BasePose& pose, const RgbImage& image, RobotStep* out);
  RobotConfig config_;
  Grid2D floor_;
  BoolGrid free_;
  BoolGrid body_;  // the stop check's grid (BodyGrid)
  Controller controller_;
  ColourParticleFilter filter_;
  MotionDecider decider_;
  std::mt19937 rng_;
  RobotPhase phase_ = RobotPhase::kIdle;
  std::optional<HandOff> handoff_;
  bool new_handoff_ = false;
  Plan plan_;
  Eigen::Vector2f goal_{0, 0};
  bool SetGoal(const Eigen::Vector2f& from);
  /// The floor point under a box's bottom centre; none when the feet are out of the image.
  std::optional<Eigen::Vector2f> FloorOf(const BasePose& pose, const ImageBox& box) const;
  int mismatch_run_ = 0;
  int search_frames_ = 0, lost_run_ = 0, since_plan_ = 0, follow_frames_ = 0;
  float reference_height_ = 0;
  std::vector<float> heights_;          // the filter's first heights
  std::vector<Eigen::Vector2f> tried_;  // viewing locations searched for this hand-off
};

/// @brief The robot in the simulated room: its camera's view and its motion.
class SimulatedRobot {
 public:
  SimulatedRobot(const SurveilScene& scene) : scene_(&scene), pose_(scene.robot_start) {}
  /// @brief The robot camera's view at time t; `intruder` gets the intruder's pixels.
  RgbImage View(double t, PersonPixels* intruder);
  /// @brief Drives (v, ω) for dt; a move into a wall is not made.
  void Drive(float v, float w, double dt);
  const BasePose& pose() const { return pose_; }
  Eigen::Isometry3f CameraPose() const;

 private:
  const SurveilScene* scene_;
  BasePose pose_;
  SimRenderer renderer_;
  std::uint64_t frame_ = 0;
};

/// @brief The figures of one trial (what `bench surveil` prints).
struct SurveilTrial {
  std::uint32_t seed = 0;
  int handoffs = 0;
  double handoff_error_m = -1;  ///< of the last hand-off before the find: |xy − truth at t|
  double mean_handoff_error_m = -1;
  double first_handoff_t = -1;  ///< [s]
  double found_t = -1;          ///< [s], −1: never found
  double time_to_find_s = -1;   ///< found_t − first_handoff_t
  bool found_right = false;     ///< the found box was on the intruder
  int frames_after = 0;         ///< frames from the find to the end
  double in_view = 0;           ///< fraction of them with the intruder in the robot's view
  double on_target = 0;         ///< fraction with the filter's box on the intruder
  /// Frames after the first hand-off in which the fixed camera cannot see the intruder (< 5 %
  /// of it visible), and the fraction of them in which the robot has it in view: what the
  /// hand-off is for.
  int hidden_frames = 0;
  double hidden_in_view = 0;
  double fixed_ms = 0, robot_ms = 0;  ///< mean processing per frame (rendering excluded)
};

/// @brief The robot's side of a trial in the simulated room: hand-offs in, one frame at a time
/// rendered, decided, driven, and scored against the truth (the figures of `SurveilTrial`).
class RobotRun {
 public:
  /// @brief `frames_csv` (may be empty): one row per frame — time, phase, pose, command, the
  /// intruder's truth and pixels in view, the robot's box of it and its B, hand-offs.
  static std::unique_ptr<RobotRun> Create(const SurveilScene& scene, const RobotConfig& config,
                                          const std::string& frames_csv, std::string* error);
  /// @brief A hand-off arrived at time t; false (ignored) for a duplicate of one already taken
  /// (the same time stamp: QoS 1 may deliver a message twice).
  bool Receive(const HandOff& h, double t);
  /// @brief `fixed_view`: the intruder's pixels in the fixed camera now (rendered here when
  /// not given).
  RobotStep Frame(double t, const PersonPixels* fixed_view = nullptr);
  const RgbImage& image() const { return image_; }  ///< the last frame's view
  const BasePose& pose() const { return body_.pose(); }
  /// @brief The trial's figures (its camera-side timing left at 0).
  bool Finish(SurveilTrial* trial, std::string* error);

 private:
  explicit RobotRun(const SurveilScene& scene) : scene_(&scene), body_(scene) {}
  const SurveilScene* scene_;
  SimulatedRobot body_;
  std::unique_ptr<SurveilRobot> robot_;
  SurveilTrial trial_;
  RgbImage image_;
  RecordFile csv_;
  std::optional<HandOff> pending_;  // for the CSV row
  std::vector<double> received_;    // the time stamps of the hand-offs taken
  double pending_error_ = 0, error_sum_ = 0, robot_ms_ = 0;
  int frames_ = 0, in_view_ = 0, on_target_ = 0, hidden_in_view_ = 0;
};

struct SurveilOptions {
  BlobConfig blobs;
  CentreConfig centre;
  RobotConfig robot;
  std::string strip_path;  ///< when set: a strip of the fixed and the robot camera's views
  std::string frames_csv;  ///< when set: RobotRun's rows
};

/// @brief The whole trial in one process (no broker): every frame the camera's sightings go to
/// the centre, its hand-offs to the robot. False + *error for a bad config.
bool RunSurveilTrial(const SurveilScene& scene, const SurveilOptions& options, SurveilTrial* trial,
                     std::string* error);

/// @brief The intruder's true floor position at t.
Eigen::Vector2f IntruderAt(const SurveilScene& scene, double t);

/// @brief Whether the robot's view shows the intruder: ≥ 25 % of its pixels visible.
bool IntruderInView(const PersonPixels& p);
/// @brief Whether a box's centre lies on the intruder's visible pixels' bounding box.
bool OnIntruder(const ImageBox& box, const PersonPixels& p);

}  // namespace pptrack
