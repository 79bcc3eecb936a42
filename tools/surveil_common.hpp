#pragma once
/// @file Shared by the surveillance processes (`fixedcam sim:surveil`, `centre`, `robot`).
#include <chrono>
#include <cstdint>
#include <string>

#include "pipeline/surveil/mqtt_link.hpp"

namespace pptrack::cli {

/// @brief "sim:surveil" or "sim:surveil?seed=N" → the seed; false + *error otherwise.
bool ParseSurveilSpec(const std::string& spec, std::uint32_t* seed, std::string* error);
/// @brief "HOST[:PORT]" → the link's host and port.
bool ParseBroker(const std::string& text, MqttConfig* config, std::string* error);

/// @brief Keeps a simulated clock in step with the wall clock: simulated time t is due `t / pace`
/// seconds after `start` (a shared `--start-at` lets processes on one machine agree on it).
struct Pacer {
  std::chrono::steady_clock::time_point start;
  double pace = 1;  ///< 0: never wait
  static Pacer At(double start_at_unix_s, double pace);
  void WaitFor(double t_sim) const;
};

/// @brief `pptrack fixedcam sim:surveil?seed=N [--mqtt HOST:PORT]`: the corner camera of the
/// simulated room; each frame's sightings published on the detections topic.
int RunFixedCamSim(const std::string& source, const std::string& mqtt, double pace, double start_at,
                   int frames);

}  // namespace pptrack::cli
