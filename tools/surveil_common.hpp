#pragma once
/// @file Shared by the surveillance commands (`fixedcam sim:surveil`, `centre`, `robot`).
#include <string>

#include "pipeline/surveil/processes.hpp"

namespace pptrack::cli {

/// @brief `pptrack fixedcam sim:surveil?seed=N [--mqtt HOST:PORT]`: the corner camera of the
/// simulated room; each frame's sightings published on the detections topic.
int RunFixedCamSim(const std::string& source, const std::string& mqtt, double pace, double start_at,
                   int frames);

}  // namespace pptrack::cli
