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

  bool IsValid(std::string* error) const;
};

/// @brief What sub-clustering did, for reporting.
struct SubclusterResult {
  std::vector<PersonCandidate> people;  ///< candidates within the limits
  int clusters_in = 0;                  ///< Euclidean clusters given
  int merged = 0;                       ///< clusters merged into another
  int split = 0;                        ///< clusters split into several people
};

/// @brief Clusters → person candidates: drop clusters taller than max_height, merge clusters whose
/// head positions on the ground are closer than merge_distance (a person cut in two), split a
/// cluster with several heads — local maxima of a 2-D height map over the ground plane, at least
/// min_height high, heads_min_distance apart and of head_prominence — giving each point to the
/// nearest head, then keep candidates within the height and width limits.
SubclusterResult SubclusterPeople(const Cloud& cloud, const std::vector<std::vector<int>>& clusters,
                                  const GroundPlane& ground, const SubclusterConfig& config);

}  // namespace pptrack
