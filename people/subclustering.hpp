#pragma once
#include <string>
#include <vector>

#include "filters/cloud.hpp"
#include "filters/ground_plane.hpp"
#include "people/person.hpp"

namespace pptrack {

/// @brief Person limits and the head-based sub-clustering of Munaro et al. 2012.
struct SubclusterConfig {
  float min_height_m = 1.3f;          ///< shorter candidates are dropped [m]
  float max_height_m = 2.3f;          ///< taller candidates are dropped [m]
  float min_width_m = 0.1f;           ///< narrower candidates are dropped [m]
  float max_width_m = 8.0f;           ///< wider candidates are dropped [m]
  float heads_min_distance_m = 0.3f;  ///< two heads are at least this far apart [m]
  float merge_distance_m = 0.4f;      ///< clusters whose head positions are closer merge [m] (PCL)
  float bin_size_m = 0.06f;           ///< height-map cell in the ground plane [m]
  float head_prominence_m = 0.12f;    ///< topographic prominence a second head needs [m]
  int min_points = 30;                ///< a sub-cluster needs more points than this
  /// Report people cut by the image's top edge (too near to be seen whole) as partial views.
  bool partial_views = true;
  /// Clusters lower than min_height but at least this high are kept aside (`low`): a person too
  /// near for the camera to see whole, whose top the image cuts, looks like that [m].
  float partial_min_height_m = 0.9f;
  /// A partial view's part above partial_min_height is no wider than this [m] (a wall is).
  float partial_max_width_m = 0.9f;
  /// A cluster lower than min_height but at least this high, which the image's top does not cut,
  /// is a low candidate (PersonCandidate::low): someone crouching, bent over, or a child. HOG
  /// must be sure of it (PipelineConfig::low_min_confidence) unless it has a standing person's
  /// profile; min_height or more: none [m].
  float low_min_height_m = 1.1f;

  bool IsValid(std::string* error) const;
};

/// @brief What sub-clustering did, for reporting.
struct SubclusterResult {
  std::vector<PersonCandidate> people;  ///< candidates within the limits
  int clusters_in = 0;                  ///< Euclidean clusters given
  int merged = 0;                       ///< clusters merged into another
  int split = 0;                        ///< clusters split into several people
  /// Clusters from min(partial_min_height, low_min_height) up to min_height, not split: whether
  /// one is a person cut by the image border, or a low person, is for the caller to say.
  std::vector<PersonCandidate> low;
};

/// @brief Clusters → person candidates: drop clusters taller than max_height, merge clusters whose
/// head positions on the ground are closer than merge_distance (a person cut in two), split a
/// cluster with several heads — local maxima of a 2-D height map over the ground plane, at least
/// min_height high, heads_min_distance apart and of head_prominence — giving each point to the
/// nearest head, then keep candidates within the height and width limits.
SubclusterResult SubclusterPeople(const Cloud& cloud, const std::vector<std::vector<int>>& clusters,
                                  const GroundPlane& ground, const SubclusterConfig& config);

}  // namespace pptrack
