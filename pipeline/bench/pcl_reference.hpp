#pragma once
/// @file PCL's own detector, `pcl::people::GroundBasedPeopleDetectionApp`, behind a small
/// interface: the peer pptrack is measured against (bench) and tested against (tests).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "filters/cloud.hpp"
#include "people/camera.hpp"

namespace pptrack {

/// @brief One cluster PCL's app reports, camera frame [m].
struct ReferencePerson {
  Eigen::Vector3f foot;    ///< PersonCluster::getTBottom (head centroid on the ground)
  Eigen::Vector3f center;  ///< PersonCluster::getTCenter
  float height_m;
  double confidence;  ///< PersonClassifier score
};

/// @brief Settings handed to PCL's app, named as in pptrack's own config.
struct ReferenceConfig {
  std::string svm_path;  ///< PCL SVM file
  CameraIntrinsics intrinsics;
  float voxel_size_m = 0.06f;
  float min_depth_m = 0.0f, max_depth_m = 5.0f;  ///< setFOV
  float min_height_m = 1.3f, max_height_m = 2.3f, min_width_m = 0.1f, max_width_m = 8.0f;
  float heads_min_distance_m = 0.3f;
};

class PclReferenceDetector {
 public:
  /// @brief nullptr + *error when the SVM file cannot be loaded.
  static std::unique_ptr<PclReferenceDetector> Create(const ReferenceConfig& config,
                                                      std::string* error);
  ~PclReferenceDetector();
  /// @brief Runs compute() from `ground` (any sign); every cluster, whatever its confidence.
  bool Detect(const Cloud::Ptr& cloud, const Eigen::Vector4f& ground,
              std::vector<ReferencePerson>* people);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pptrack
