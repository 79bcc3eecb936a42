#pragma once
#include <Eigen/Core>

namespace pptrack {

/// @brief Ground truth of one person in one frame (the simulator's, or a recording's gt.csv).
struct GroundTruth {
  int frame = 0;
  double t = 0;              ///< [s]
  int id = 0;                ///< 0 = the target
  Eigen::Vector2f position = Eigen::Vector2f::Zero();  ///< world floor position [m]
  float height_m = 0;
  float visible_fraction = 0;      ///< visible pixels / pixels it would cover alone
  bool has_box = false;            ///< false when no pixel of it is visible
  int u = 0, v = 0, w = 0, h = 0;  ///< bounding box of its visible pixels [px]
};

}  // namespace pptrack
