#pragma once
#include <map>
#include <string>
#include <vector>

#include "people/camera.hpp"
#include "pipeline/ground_truth.hpp"
#include "pipeline/report/mot_eval.hpp"

namespace pptrack {

/// @brief The simulator's gt.csv (`frame,t,id,x,y,height,visible,u,v,w,h`): the people at least
/// `min_visible` visible are to be found; the others are ignore regions, or left out, as `below`
/// says (GroundTruthObject). False + *error naming the line when malformed or when an id is
/// twice in one frame.
bool ReadGroundTruthCsv(const std::string& path, float min_visible, std::vector<MotObject>* out,
                        std::string* error, BelowVisible below = BelowVisible::kIgnore);

/// @brief gt.csv: the header, and one row (the box fields empty when nothing is visible).
std::string GroundTruthCsvHeader();
std::string GroundTruthCsvRow(const GroundTruth& g);

/// @brief tracks_mot.csv (`frame,id,x,y,is_target`), as `pptrack track` writes it. False + *error
/// naming the line when malformed or when a track id is twice in one frame.
bool ReadTracksCsv(const std::string& path, std::vector<MotObject>* out, std::string* error);

/// @brief A MOTChallenge ground truth (`gt/gt.txt`: frame,id,x,y,w,h[,conf,class,visibility],
/// boxes 1-based): frame → the boxes of the people it counts (conf 1 and class 1, pedestrians;
/// every box when the file has no class column), and into `ignore` (when given) those of its
/// distractor classes, which MOTChallenge's evaluation neither counts nor holds against a
/// detection: 2 person on a vehicle, 7 static person, 8 distractor, 12 reflection. False +
/// *error naming a malformed line.
bool ReadMotChallengeBoxes(const std::string& path, std::map<int, std::vector<ImageBox>>* truth,
                           std::string* error,
                           std::map<int, std::vector<ImageBox>>* ignore = nullptr);

}  // namespace pptrack
