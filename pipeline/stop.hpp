#pragma once
/// @file A process-wide, cooperative stop: SIGINT, SIGTERM and SIGHUP (or a caller, e.g. a ROS
/// node's shutdown) ask for it; every run loop and every wait of the library checks it, ends
/// within a fraction of a second, and leaves its results written.
#include <string>

namespace pptrack {

/// @brief Asks every loop and wait of the library to end (safe in a signal handler).
void RequestStop(int signal = 0);
/// @brief True once a stop was asked for.
bool StopRequested();
/// @brief The signal that asked for the stop (0: none, or a caller without one).
int StopSignal();
/// @brief "SIGINT", "SIGTERM", "SIGHUP", or "a stop request".
std::string StopSignalName(int signal);

/// @brief For its lifetime, SIGINT, SIGTERM and SIGHUP request a stop (RequestStop) instead of
/// ending the process; a second signal while the stop is under way ends the process as the
/// signal would. The previous handlers come back after. Clears an earlier stop.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  void (*previous_[3])(int);
};

}  // namespace pptrack
