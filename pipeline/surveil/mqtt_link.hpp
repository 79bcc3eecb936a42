#pragma once
/// @file The transport between the fixed cameras, the control centre and the robot: MQTT through
/// a broker (Debian mosquitto, client libmosquitto). One link per process; it reconnects with
/// back-off by itself, and QoS 1 messages published while the broker is away are kept and sent
/// once it is back, until the broker has acknowledged each (no hand-off is lost).
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace pptrack {

struct MqttConfig {
  std::string host = "127.0.0.1";
  int port = 1883;
  std::string client_id;      ///< needed for a persistent session
  bool clean_session = true;  ///< false: the broker keeps our QoS 1 subscriptions' messages
  int keepalive_s = 5;
  /// Exponential back-off between reconnection attempts (libmosquitto counts whole seconds).
  double reconnect_min_s = 1.0, reconnect_max_s = 4.0;
  bool IsValid(std::string* error) const;
};

/// @brief Topic names, one per kind of message (JSON payloads carry a "version").
struct MqttTopics {
  static constexpr const char* kDetections = "pptrack/detections";
  static constexpr const char* kTags = "pptrack/tags";
  static constexpr const char* kHandOff = "pptrack/handoff";
  static constexpr const char* kRobotStatus = "pptrack/robot/status";
};

class MqttLink {
 public:
  using Handler = std::function<void(const std::string& topic, const std::string& payload)>;
  /// @brief Starts connecting (in the background) and returns at once; nullptr + *error for a
  /// bad config or when libmosquitto cannot start. Use WaitConnected to wait for the broker.
  static std::unique_ptr<MqttLink> Start(const MqttConfig& config, Handler on_message,
                                         std::string* error);
  ~MqttLink();
  /// @brief Subscribes now and after every reconnect.
  bool Subscribe(const std::string& topic, int qos, std::string* error);
  /// @brief QoS 0: sent if connected, else dropped (false). QoS 1: kept until acknowledged,
  /// sent again after a reconnect.
  bool Publish(const std::string& topic, const std::string& payload, int qos, std::string* error);
  bool WaitConnected(double timeout_s) const;
  bool connected() const;
  /// @brief QoS 1 messages not acknowledged yet.
  std::size_t pending() const;
  int reconnects() const;
  struct Impl;

 private:
  MqttLink() = default;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pptrack
