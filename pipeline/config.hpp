#pragma once
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>

#include "filters/ground_plane.hpp"
#include "filters/voxel_grid.hpp"
#include "people/camera.hpp"
#include "people/euclidean_clustering.hpp"
#include "people/hog_classifier.hpp"
#include "people/subclustering.hpp"

namespace pptrack {

/// @brief Every stage's settings; each stage sees only its own struct.
struct PipelineConfig {
  CameraIntrinsics intrinsics;                   ///< for unorganized clouds and projection
  VoxelGridConfig voxel;                         ///< voxel grid + range crop
  GroundConfig ground;                           ///< automatic ground, refit, removal
  std::optional<Eigen::Vector4f> ground_coeffs;  ///< user's plane (any sign); unset = automatic
  /// "Up" in the camera frame for the automatic ground's tilt prior (gravity from an IMU, a
  /// mount's known pitch). Unset: the world's z seen from the first frame's pose when it has
  /// one (tf, a poses file, the simulator), else ground.camera_up (the camera's −y).
  std::optional<Eigen::Vector3f> camera_up;
  ClusterConfig cluster;    ///< Euclidean clustering
  SubclusterConfig person;  ///< head sub-clustering and person limits
  bool use_hog = true;      ///< HOG confirmation (needs colour)
  HogConfig hog;            ///< classifier and its search
  /// Candidates scoring at or below this are rejected; NaN = the classifier's Eq. (18) minimum.
  double min_confidence = std::numeric_limits<double>::quiet_NaN();
  /// A low candidate (SubclusterConfig::low_min_height_m) without a standing person's profile
  /// must score at least this: the SVM's own decision boundary, not min_confidence's loosened one.
  double low_min_confidence = 0.0;

  /// The settings PCL's people app derives from the voxel size; a set one is used as given.
  struct FromVoxel {
    std::optional<float> ground_band_m, cluster_tolerance_m, height_bin_m;
    std::optional<int> ground_min_inliers, cluster_min_points, cluster_max_points;
  };
  FromVoxel given;

  /// @brief The voxel size and what PCL's people app derives from it (unless `given`): ground
  /// band and cluster tolerance 2 × voxel, ground inliers 300·0.06/voxel, cluster sizes from the
  /// person limits, the height-map bin = voxel.
  void DeriveFromVoxel(float voxel_size_m);
  /// @brief False with the first violated constraint in *error.
  bool IsValid(std::string* error) const;
};

}  // namespace pptrack
