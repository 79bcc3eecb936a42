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
}

bool PipelineConfig::IsValid(std::string* error) const {
  if (!intrinsics.IsValid(error) || !voxel.IsValid(error) || !ground.IsValid(error) ||
      !cluster.IsValid(error) || !person.IsValid(error))
    return false;
  if (use_hog && !hog.IsValid(error)) return false;
  if (ground_coeffs) {
    GroundPlane p;
    if (!GroundPlane::FromCoefficients(*ground_coeffs, &p))
      return Violation(error, "ground a,b,c,d finite with (a,b,c) != 0");
  }
  return true;
}

}  // namespace pptrack
