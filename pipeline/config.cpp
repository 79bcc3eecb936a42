#include "pipeline/config.hpp"

#include <cmath>

#include "filters/validate.hpp"

namespace pptrack {

void PipelineConfig::DeriveFromVoxel(float v) {
  voxel.leaf_size_m = v;
  ground.inlier_band_m = 2.0f * v;
  ground.min_inliers = int(300.0f * 0.06f / v);
  cluster.tolerance_m = 2.0f * v;
  cluster.min_points = int(person.min_height_m * person.min_width_m / v / v);
  cluster.max_points = int(person.max_height_m * person.max_width_m / v / v);
  person.bin_size_m = v;
  // Given explicitly, they override what the voxel size implies.
  if (given.ground_band_m) ground.inlier_band_m = *given.ground_band_m;
  if (given.ground_min_inliers) ground.min_inliers = *given.ground_min_inliers;
  if (given.cluster_tolerance_m) cluster.tolerance_m = *given.cluster_tolerance_m;
  if (given.cluster_min_points) cluster.min_points = *given.cluster_min_points;
  if (given.cluster_max_points) cluster.max_points = *given.cluster_max_points;
  if (given.height_bin_m) person.bin_size_m = *given.height_bin_m;
}

bool PipelineConfig::IsValid(std::string* error) const {
  if (!intrinsics.IsValid(error) || !voxel.IsValid(error) || !ground.IsValid(error) ||
      !cluster.IsValid(error) || !person.IsValid(error))
    return false;
  if (use_hog && !hog.IsValid(error)) return false;
  if (!std::isfinite(low_min_confidence)) return Violation(error, "hog low_min_confidence finite");
  if (camera_up && !(camera_up->allFinite() && camera_up->norm() > 1e-6f))
    return Violation(error, "camera up x,y,z finite and not 0");
  if (ground_coeffs) {
    GroundPlane p;
    if (!GroundPlane::FromCoefficients(*ground_coeffs, &p))
      return Violation(error, "ground a,b,c,d finite with (a,b,c) != 0");
  }
  return true;
}

}  // namespace pptrack
