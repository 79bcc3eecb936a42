#pragma once
/// @file The surveillance roles as processes on an MQTT broker (cooperative-surveillance.txt
/// §2–§3): the corner camera publishing its sightings, the control centre turning them into
/// hand-offs, the robot acting on them. `pptrack fixedcam sim:surveil`, `pptrack centre` and
/// `pptrack robot` bind flags to these; a ROS node or a service could host them the same way.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/surveil/mqtt_link.hpp"
#include "pipeline/surveil/surveil_sim.hpp"

namespace pptrack {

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
  /// @brief Sleeps until `t_sim` is due; false when a stop (StopRequested) came first.
  bool WaitFor(double t_sim) const;
};

/// @brief Messages from the link's thread, taken by the process's loop.
class Inbox {
 public:
  void Push(const std::string& topic, const std::string& payload);
  /// @brief The oldest message (topic, payload); false when none came within `timeout_s`.
  bool Pop(std::pair<std::string, std::string>* item, double timeout_s);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<std::string, std::string>> items_;
};

/// @brief A line of a process's log (the caller prefixes it with who it is).
using ProcessLog = std::function<void(const std::string&)>;

/// @brief A persistent-session link for `who` to `broker` ("HOST[:PORT]"), subscribed (QoS 1) to
/// `topics` with their messages pushed to `inbox`; nullptr + *error when no broker answers
/// within `connect_s`.
std::unique_ptr<MqttLink> ConnectProcess(const std::string& who, const std::string& broker,
                                         double connect_s, const std::vector<std::string>& topics,
                                         Inbox* inbox, const ProcessLog& log, std::string* error);

/// @brief Waits until the broker has every QoS 1 message, at most `timeout_s`.
bool DrainLink(const MqttLink& link, double timeout_s);

/// @brief The control centre on `link`: detections and tags from `inbox` (tags merged into
/// `tags` by time) until `idle_s` pass without a message (`first_wait_s` before the first); one
/// instant is every camera's message of one frame, or older frames once a later one is complete.
struct CentreProcessOptions {
  int cameras = 1;
  /// No message for idle_s while connected (first_wait_s before the first): the end. While the
  /// broker is unreachable the centre waits for it.
  double idle_s = 3.0, first_wait_s = 73.0;
  /// A frame that not every camera reported is decided once a message late_s newer came.
  double late_s = 1.0;
};
struct CentreProcessSummary {
  int messages = 0, dropped = 0, handoffs = 0;
};
CentreProcessSummary RunCentreProcess(ControlCentre& centre, std::vector<TagFix> tags, Inbox& inbox,
                                      MqttLink& link, const CentreProcessOptions& options,
                                      const ProcessLog& log);

/// @brief The robot on `link`, one simulated frame of `scene` after another at `pacer`'s pace:
/// hand-offs from `inbox` (one from its future held until its time), its status every 10th frame.
struct RobotProcessSummary {
  int dropped = 0, duplicates = 0;
};
RobotProcessSummary RunRobotProcess(RobotRun& run, const SurveilScene& scene, Inbox& inbox,
                                    MqttLink& link, const Pacer& pacer, const ProcessLog& log);

/// @brief The corner camera of `scene` for `frames` frames (its station already warmed up on the
/// empty room): each frame's sightings published on the detections topic when `link` is set.
struct FixedCamProcessSummary {
  int frames = 0, sightings = 0, unsent = 0;
};
bool RunFixedCamProcess(const SurveilScene& scene, CameraStation& camera, MqttLink* link,
                        const Pacer& pacer, int frames, FixedCamProcessSummary* summary,
                        std::string* error);

/// @brief A trial as one JSON line (result.json) and as one human line (the trial's table row).
std::string SurveilTrialJson(const SurveilTrial& trial);
std::string SurveilTrialLine(const SurveilTrial& trial);

}  // namespace pptrack
