#pragma once
#include <string>
#include <vector>

#include "pipeline/mot_eval.hpp"

namespace pptrack {

/// @brief The simulator's gt.csv (`frame,t,id,x,y,height,visible,u,v,w,h`): the people at least
/// `min_visible` visible (a person the camera does not see cannot be tracked). False + *error
/// naming the line when malformed.
bool ReadGroundTruthCsv(const std::string& path, float min_visible, std::vector<MotObject>* out,
                        std::string* error);

/// @brief tracks_mot.csv (`frame,id,x,y,is_target`), as `pptrack track` writes it.
bool ReadTracksCsv(const std::string& path, std::vector<MotObject>* out, std::string* error);

}  // namespace pptrack
