#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/config.hpp"
#include "pipeline/frame.hpp"

namespace pptrack {

/// @brief Milliseconds spent in each stage of one frame.
struct StageTimes {
  double voxel_ms = 0, ground_ms = 0, cluster_ms = 0, subcluster_ms = 0, hog_ms = 0, total_ms = 0;
};

/// @brief Everything one frame's detection produced.
struct DetectionResult {
  bool ok = false;  ///< false: `error` says why nothing was detected
  std::string error;
  GroundPlane ground;                   ///< the plane after this frame's refit
  bool ground_refit = false;            ///< false: too few inliers, the previous plane was kept
  Cloud::Ptr filtered;                  ///< voxel cloud; candidates' indices point into it
  std::vector<PersonCandidate> people;  ///< confirmed (or all candidates when HOG is off)
  /// Candidates the HOG stage rejected, and, when HOG is on, those whose head a nearer surface
  /// hides (their top is the occluder's edge; HOG's score on their box is the occluder's).
  std::vector<PersonCandidate> rejected;
  /// People cut by the image's top edge (too near to be seen whole): lower than min_height, or
  /// rejected by HOG, which needs the whole body. Not confirmed; `partial` is set.
  std::vector<PersonCandidate> partial;
  bool hog_applied = false;  ///< false when the frame has no colour or HOG is off
  std::size_t points_in = 0, points_filtered = 0, points_above_ground = 0;
  int clusters = 0;
  StageTimes times;
};

/// @brief Ground-plane people detection of one frame after another:
/// voxel grid → ground (estimate once, refit each frame) → cluster → sub-cluster → HOG confirm.
class PeopleDetector {
 public:
  /// @brief nullptr and *error when the config is invalid or the HOG classifier cannot be built.
  static std::unique_ptr<PeopleDetector> Create(const PipelineConfig& config, std::string* error);

  DetectionResult Detect(const Frame& frame);
  /// @brief Forgets the carried plane: back to the user's plane, or to automatic estimation.
  void ResetGround();
  const PipelineConfig& config() const { return config_; }
  /// @brief Bounds of Eq. (18) in use.
  HogBounds hog_bounds() const { return bounds_; }

 private:
  // The stages of Detect, each timed into r->times by a ScopedTimer; false: r->error is set.
  bool Filter(const Frame& frame, DetectionResult* r);
  bool RemoveGround(const Frame& frame, DetectionResult* r, std::vector<int>* above);
  std::vector<std::vector<int>> Cluster(const std::vector<int>& above, DetectionResult* r);
  /// @brief The sub-clusters tall enough to be whole people, and with HOG the low ones seen whole
  /// (PersonCandidate::low); the low ones cut by the image's top edge go to r->partial.
  std::vector<PersonCandidate> Subcluster(const Frame& frame,
                                          const std::vector<std::vector<int>>& clusters,
                                          DetectionResult* r);
  void Confirm(const Frame& frame, const std::vector<std::vector<int>>& clusters,
               std::vector<PersonCandidate> people, DetectionResult* r);
  /// @brief Whether HOG confirms this frame's candidates (a classifier, and colour to run it on).
  bool HogApplies(const Frame& frame) const {
    return hog_ && frame.has_color && !frame.image.empty();
  }
  /// @brief Moves `p` into r->partial when it is a partial view (cut by the image's top edge).
  bool TakePartial(const Frame& frame, const std::vector<std::vector<int>>& clusters,
                   PersonCandidate& p, DetectionResult* r);

  PipelineConfig config_;
  std::unique_ptr<VoxelGrid> voxel_grid_;
  std::unique_ptr<HogClassifier> hog_;
  HogBounds bounds_{};
  double min_confidence_ = 0;
  std::optional<GroundPlane> ground_;  // carried from frame to frame
  std::optional<GroundPlane> anchor_;  // the first estimate or the user's plane: refits stay near
  std::vector<int> cluster_of_;        // per filtered point: its Euclidean cluster, −1 none
};

}  // namespace pptrack
