#pragma once
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "filters/cloud.hpp"
#include "filters/ground_plane.hpp"
#include "people/camera.hpp"

namespace pptrack {

/// @brief A person-shaped cluster standing on the ground, in the camera frame.
struct PersonCandidate {
  std::vector<int> indices;                ///< its points, indices into the above-ground cloud
  Eigen::Vector3f centroid{0, 0, 0};       ///< mean of its points [m]
  Eigen::Vector3f head_centroid{0, 0, 0};  ///< mean of the top eighth of its height [m]
  Eigen::Vector3f foot{0, 0, 0};           ///< head centroid dropped onto the ground plane [m]
  Eigen::Vector3f top{0, 0, 0};            ///< foot + height along the ground normal [m]
  float height_m = 0;                      ///< highest point above the ground [m]
  float width_m = 0;                       ///< extent across the view, in the ground plane [m]
  /// Extent across the view of the top 0.2 m (the head) and the widest 0.1 m slice 0.3–0.6 m
  /// below the top (the shoulders), and the height of the lowest point above the ground [m].
  float head_width_m = 0, shoulder_width_m = 0, lowest_m = 0;
  Eigen::Vector2f top_px{0, 0}, bottom_px{0, 0}, center_px{0, 0};  ///< projections [px]
  ImageBox box;  ///< top..foot, width = height / 2, around center_px [px]
  double confidence = std::numeric_limits<double>::quiet_NaN();  ///< raw HOG+SVM score
  double rho_hog = std::numeric_limits<double>::quiet_NaN();     ///< Eq. (18) similarity in [0,1]
  /// Cut by the image's top edge: a person too near to be seen whole. HOG cannot confirm such a
  /// view; it may only update a person already tracked (see PeopleDetector).
  bool partial = false;
  /// Lower than a standing adult (SubclusterConfig::low_min_height_m) and seen whole: someone
  /// crouching, bent over, or a child. A person only when HOG is sure or it has a standing
  /// person's profile (see PeopleDetector).
  bool low = false;
};

/// @brief Statistics of the points `indices` of `cloud` as a standing person; `box` etc. are filled
/// by `ProjectCandidate`.
PersonCandidate MakeCandidate(const Cloud& cloud, std::vector<int> indices,
                              const GroundPlane& ground);

/// Shoulders, whatever the pose, seen from the front, the back or bent over: at least this wide
/// across the view [m]. A pole, a lamp stand, a chair's back seen edge-on are narrower.
constexpr float kMinShoulderWidthM = 0.3f;

/// @brief A standing person's profile in depth: seen from the legs (lowest point at most 0.5 m
/// above the floor) to a head at most 0.7 of the width of shoulders at least 0.3 m wide. The
/// clutter HOG rejects in real rooms (a lamp, a picture, a door frame's edge) has no such profile;
/// a person seen head on or from behind has, side-on often not.
bool HasStandingProfile(const PersonCandidate& person);

/// @brief Fills the candidate's image-space fields from its 3-D top, foot and middle.
void ProjectCandidate(const CameraIntrinsics& intrinsics, PersonCandidate* person);

}  // namespace pptrack
