#pragma once
/// @file The closed loop in the simulator (`pptrack bench follow`): the robot drives on
/// pptrack's commands while the trial tallies what a follower is judged by.
#include <cstdint>
#include <string>

#include "mapping/navigation.hpp"

namespace pptrack {

/// @brief What one closed-loop trial measured.
struct FollowTrial {
  double in_view = 0;          ///< share of the frames with the target ≥ 25 % visible
  double median_distance = 0;  ///< robot to target on the floor [m]
  int collisions = 0;          ///< contacts with boxes and people (not frames in contact)
  int losses = 0, reacquired = 0, search_frames = 0;
  std::string first_collision;  ///< what was hit, when, and who moved
  std::string error;            ///< non-empty: the trial could not run
};

/// @brief Scenario `scenario` ("follow", "loss") with `seed`, the robot driven by a Navigator
/// with `nav` on pptrack's default tracking.
FollowTrial RunFollowTrial(const std::string& scenario, std::uint32_t seed,
                           const NavigationConfig& nav);

/// @brief Whether a trial of `scenario` succeeded (`bench follow`'s tally): a "follow" trial when
/// the target was in view ≥ 95 % of the frames, with no contact, at a median distance within
/// 0.2 m of the follow distance; a "loss" trial when it was lost at least once and re-acquired
/// after every loss. False for a trial that could not run.
bool FollowTrialSucceeded(const std::string& scenario, const FollowTrial& trial,
                          const NavigationConfig& nav);

}  // namespace pptrack
