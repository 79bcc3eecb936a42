#pragma once
#include <memory>
#include <string>
#include <vector>

#include "pipeline/sim/sim_world.hpp"

namespace pptrack {

/// @brief The people of a real RGB-D frame (e.g. PCL's five_people.pcd) as point models: pptrack's
/// detector (automatic ground, OpenCV HOG) finds them; each keeps the full-resolution points of its
/// voxels plus its feet (the points just above the floor under it), in a person frame whose x
/// points away from the recording camera (these people walk away from it). False + *error when
/// the file cannot be read or holds nobody.
bool LoadRealPeople(const std::string& pcd_path,
                    std::vector<std::shared_ptr<const PointModel>>* models, std::string* error);

}  // namespace pptrack
