#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "people/tracker.hpp"
#include "pipeline/people_detector.hpp"

namespace pptrack {

/// @brief Settings of detection + tracking.
struct TrackingConfig {
  PipelineConfig detection;
  TrackerConfig tracker;
  float occlusion_margin_m = 0.4f;  ///< something this much nearer than a track hides it [m]
  /// The probes look at a track's torso: this high above its floor position [m].
  float probe_height_m = 1.0f;
  /// ... seen only this far in front of the camera at least (nearer: out of view) [m].
  float probe_min_depth_m = 0.3f;
  /// The occlusion probe's depth window: the median of a (2·half + 1)² grid of pixels, `step`
  /// apart, around the torso's pixel, with at least `min_pixels` finite depths [px].
  int probe_window_half_px = 6, probe_window_step_px = 3, probe_min_pixels = 5;
  /// A detection's points are the near side of a body: its centre is about 0.1 m further along
  /// the camera's ray. Moving detections by this much improves the position error of one person
  /// but costs MOTA in a crowd, so the default leaves them (docs/BENCHMARKS.md) [m].
  float body_offset_m = 0.0f;
  /// The candidates HOG rejected go to the tracker as low-confidence detections, matched after the
  /// confirmed ones to the tracks left without one (ByteTrack's second stage).
  bool track_rejected = true;
  bool IsValid(std::string* error) const;
};

/// @brief Whether a camera sees a person standing on floor point `xy` (world): the torso, at
/// probe_height_m, projects into the image and lies within the depth range the detector keeps
/// (voxel min_depth_m / max_depth_m, and at least probe_min_depth_m). A person beyond the range
/// is out of view, not hidden.
bool TorsoInView(const TrackingConfig& config, const CameraIntrinsics& K,
                 const Eigen::Isometry3f& T_camera_world, const Eigen::Vector2f& xy);

/// @brief One frame through detection and tracking.
struct TrackingResult {
  DetectionResult detection;
  /// The detections in the world frame, as tracked: detection.people, then detection.partial,
  /// then (with track_rejected) detection.rejected.
  std::vector<TrackDetection> inputs;
  TrackerFrame tracks;
  std::vector<TrackerFrame> also;  ///< the extra trackers' results, same detections and probes
  Eigen::Isometry3f T_world_camera = Eigen::Isometry3f::Identity();
};

/// @brief Detection → world frame → joint-likelihood tracking. The world frame is the frame's
/// `T_world_camera` when it has one (simulator, poses file); otherwise a floor frame fixed at the
/// first frame (z up along the ground normal, x forward, origin below the camera), so a static
/// camera needs no pose.
class PeopleTracking {
 public:
  static std::unique_ptr<PeopleTracking> Create(const TrackingConfig& config, std::string* error);
  /// @brief Detects and tracks; `also` are further trackers fed the same detections (baselines).
  TrackingResult Process(const Frame& frame, const std::vector<Tracker*>& also = {});
  bool TrackExisted(int id) const { return tracker_->Existed(id); }

 private:
  TrackingConfig config_;
  std::unique_ptr<PeopleDetector> detector_;
  std::unique_ptr<Tracker> tracker_;
  std::optional<Eigen::Isometry3f> floor_frame_;  // T_world_camera of a camera without pose
};

/// @brief T_world_camera of the floor frame under a camera that sees `ground` (camera frame).
Eigen::Isometry3f FloorFrame(const GroundPlane& ground);

}  // namespace pptrack
