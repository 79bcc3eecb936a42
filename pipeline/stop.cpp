#include "pipeline/stop.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>

namespace pptrack {
namespace {

std::atomic<int> g_stop{-1};  // -1: none; 0: a caller's request; else the signal
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

// The first signal asks for a stop; a second one, while the stop is under way, ends the
// process as the signal would have (signal and raise are async-signal-safe).
extern "C" void OnStopSignal(int signal) {
  if (g_stop.load() > 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_stop.store(signal);
}

}  // namespace

void RequestStop(int signal) { g_stop.store(signal); }
bool StopRequested() { return g_stop.load() >= 0; }
int StopSignal() { return std::max(0, g_stop.load()); }

std::string StopSignalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a stop request";
  }
}

StopOnSignals::StopOnSignals() {
  g_stop.store(-1);
  for (int k = 0; k < 3; ++k) previous_[k] = std::signal(kSignals[k], OnStopSignal);
}

StopOnSignals::~StopOnSignals() {
  for (int k = 0; k < 3; ++k) std::signal(kSignals[k], previous_[k]);
}

}  // namespace pptrack
