#pragma once
/// @file The figures of `pptrack bench detect`: pptrack's detector and PCL's
/// GroundBasedPeopleDetectionApp on the same frame, same settings, same ground plane, same
/// process; medians over repeats.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "pipeline/bench/pcl_reference.hpp"
#include "pipeline/people_detector.hpp"

namespace pptrack {

/// @brief Medians [ms] of each stage, and the last repeat's people of both detectors.
struct DetectBenchFigures {
  double image = 0, voxel = 0, ground = 0, cluster = 0, subcluster = 0, hog = 0;
  double ours = 0;  ///< the colour image (PCL's app builds it inside compute) + detection
  double pcl = 0;
  DetectionResult result;
  std::vector<ReferencePerson> theirs;
};

/// @brief `repeats` runs of both on `frame` (the detector's ground reset before each, its
/// config's plane given to PCL's app); false + *error when the config has no ground plane.
bool MeasureDetectors(const Frame& frame, PeopleDetector& detector, PclReferenceDetector& reference,
                      int repeats, DetectBenchFigures* figures, std::string* error);

/// @brief How many of `a` have a partner in `b` within `tol` [m] (greedy, first come).
int CountMatchedFeet(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b,
                     double tol);

/// @brief The process's peak resident memory [MB] (getrusage).
double PeakResidentMb();

}  // namespace pptrack
