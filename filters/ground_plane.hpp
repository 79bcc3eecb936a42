#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "filters/cloud.hpp"

namespace pptrack {

/// @brief A floor plane n·p + d = 0 in the camera frame, |n| = 1, n pointing up (towards the
/// camera side), so `HeightOf(p)` is the height of p above the floor [m].
struct GroundPlane {
  Eigen::Vector4f coeffs{0.0f, -1.0f, 0.0f, 1.0f};  ///< (a, b, c, d), default: 1 m below the camera

  /// @brief From any (a, b, c, d) with a non-zero normal: normalised, normal turned towards the
  /// camera (origin above the floor). False when the normal is zero or a value is not finite.
  static bool FromCoefficients(const Eigen::Vector4f& abcd, GroundPlane* plane);
  /// @brief Signed height of p above the plane [m].
  float HeightOf(const Eigen::Vector3f& p) const { return coeffs.head<3>().dot(p) + coeffs[3]; }
  /// @brief p moved along the normal onto the plane.
  Eigen::Vector3f Project(const Eigen::Vector3f& p) const {
    return p - HeightOf(p) * coeffs.head<3>();
  }
  Eigen::Vector3f Normal() const { return coeffs.head<3>(); }
};

/// @brief Settings of ground estimation, refit and removal.
struct GroundConfig {
  float inlier_band_m = 0.12f;  ///< |height| <= band is ground [m]; default 2 × voxel (PCL app)
  float max_tilt_deg = 30.0f;   ///< RANSAC prior: normal within this of camera_up [deg]
  /// RANSAC prior: the normal leans at most this far towards the camera's x axis (a camera
  /// rolled about its optical axis) [deg]; 90: no limit beyond max_tilt_deg.
  float max_roll_deg = 90.0f;
  /// When the up is the camera's own axis (no pose, no given up) and no plane meets the prior, a
  /// second search for a camera pitched down: normal within this of camera_up, rolled at most
  /// pitched_max_roll_deg, and nothing under it [deg]; 0: no second search.
  float pitched_max_tilt_deg = 85.0f;
  float pitched_max_roll_deg = 20.0f;  ///< the second search's roll limit [deg]
  int ransac_iterations = 400;         ///< plane hypotheses tried by the automatic estimate
  /// @brief Hypotheses tried at most while none is floor-like (nothing under it): 10 × the
  /// iterations, but no more than 10 000 beyond them (a search stays under a second).
  int MaxRansacIterations() const {
    return std::max(ransac_iterations, std::min(10 * ransac_iterations, 10000));
  }
  int min_inliers = 300;    ///< fewer inliers: no plane / keep the previous; default 300
  std::uint32_t seed = 42;  ///< RANSAC random seed (runs are reproducible)
  Eigen::Vector3f camera_up{0.0f, -1.0f, 0.0f};  ///< "up" in the camera frame (y is down)
  /// A per-frame refit that leaves the anchor (the first estimate, or the user's plane) by more
  /// than this is refused and the previous plane kept: a robot's camera is mounted rigidly, and a
  /// refit on a sliver of floor (a person filling the view) drifts without bound [deg]. 90: off.
  float max_refit_deg = 5.0f;
  float max_refit_shift_m = 0.1f;  ///< ... or moves the camera's height by more than this [m]

  bool IsValid(std::string* error) const;
};

/// @brief A plane estimate and the evidence for it.
struct GroundEstimate {
  bool found = false;       ///< false: no plane met the prior with enough inliers
  GroundPlane plane;        ///< the estimate (or the previous plane when `found` is false)
  std::size_t inliers = 0;  ///< points within the band of `plane`
  /// Nothing under it: at most a tenth of `inliers` lie two bands or more below `plane`.
  bool floor_like = false;
};

/// @brief Automatic ground: RANSAC over planes whose normal is within max_tilt_deg of camera_up
/// (and within max_roll_deg of the camera's y-z plane),
/// with at least min_inliers inliers. A floor has nothing under it: a hypothesis with more than a
/// tenth of its inlier count two bands or more below it loses to any that has not, and while none
/// has been drawn up to 10 × ransac_iterations are tried. Otherwise the lowest wins — a hypothesis
/// replaces the best one when its inliers lie more than one band below it while the best one's
/// do not lie below the hypothesis (a floor under a table top), else when it has more inliers;
/// then two least-squares refits on the inliers.
GroundEstimate EstimateGroundRansac(const Cloud& cloud, const GroundConfig& config);

/// @brief Per-frame update (what PCL's people app does): least-squares refit on the points within
/// the band of `previous`; when fewer than min_inliers, or when the refit leaves `anchor` (if
/// given) by more than max_refit_deg / max_refit_shift_m, `previous` is kept and found = false.
GroundEstimate RefitGround(const Cloud& cloud, const GroundPlane& previous,
                           const GroundConfig& config, const GroundPlane* anchor = nullptr);

/// @brief Indices of the points whose |height| above `plane` exceeds band_m (the non-ground).
std::vector<int> AboveGroundIndices(const Cloud& cloud, const GroundPlane& plane, float band_m);

/// @brief Angle between two planes' normals [deg].
float PlaneAngleDeg(const GroundPlane& a, const GroundPlane& b);

}  // namespace pptrack
