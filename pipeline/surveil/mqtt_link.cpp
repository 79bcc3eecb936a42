#include "pipeline/surveil/mqtt_link.hpp"

#include <mosquitto.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <thread>
#include <vector>

#include "filters/validate.hpp"

namespace pptrack {

bool MqttConfig::IsValid(std::string* error) const {
  if (host.empty()) return Violation(error, "mqtt host not empty");
  if (port < 1 || port > 65535) return Violation(error, "1 <= mqtt port <= 65535");
  if (!clean_session && client_id.empty())
    return Violation(error, "a persistent mqtt session needs a client id");
  if (keepalive_s < 1) return Violation(error, "mqtt keepalive >= 1 s");
  if (!(reconnect_min_s > 0 && reconnect_max_s >= reconnect_min_s))
    return Violation(error, "0 < mqtt reconnect_min <= reconnect_max");
  return true;
}

namespace {
struct Library {  // mosquitto_lib_init once per process
  Library() { mosquitto_lib_init(); }
  ~Library() { mosquitto_lib_cleanup(); }
};
void EnsureLibrary() { static Library library; }
}  // namespace

struct MqttLink::Impl {
  MqttConfig config;
  Handler on_message;
  mosquitto* mosq = nullptr;
  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  bool connected = false;
  int connects = 0;
  std::vector<std::pair<std::string, int>> subscriptions;
  struct Message {
    std::string topic, payload;
  };
  std::map<int, Message> in_flight;  // mid → QoS 1 message sent, not acknowledged
  std::vector<Message> outbox;       // QoS 1 messages waiting for a connection
  std::atomic<bool> stop{false};
  std::thread network;

  // The network thread: connect (back-off doubling from reconnect_min to reconnect_max while the
  // broker is away), then service the connection until it breaks, and again.
  void Run() {
    double delay = config.reconnect_min_s;
    bool ever = false;
    while (!stop) {
      const int rc =
          ever ? mosquitto_reconnect(mosq)
               : mosquitto_connect(mosq, config.host.c_str(), config.port, config.keepalive_s);
      if (rc != MOSQ_ERR_SUCCESS) {
        Sleep(delay);
        delay = std::min(config.reconnect_max_s, 2 * delay);
        continue;
      }
      ever = true;
      delay = config.reconnect_min_s;
      while (!stop && mosquitto_loop(mosq, 100, 1) == MOSQ_ERR_SUCCESS) {
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        connected = false;
        changed.notify_all();
      }
      if (!stop) Sleep(delay);
    }
  }
  void Sleep(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!stop && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  void SendLocked(const Message& m) {  // mutex held
    int mid = 0;
    const int rc = mosquitto_publish(mosq, &mid, m.topic.c_str(), int(m.payload.size()),
                                     m.payload.data(), 1, false);
    if (rc == MOSQ_ERR_SUCCESS)
      in_flight[mid] = m;
    else
      outbox.push_back(m);
  }

  static void OnConnect(mosquitto*, void* self, int rc) {
    auto* d = static_cast<Impl*>(self);
    if (rc != 0) return;
    std::lock_guard<std::mutex> lock(d->mutex);
    d->connected = true;
    ++d->connects;
    for (const auto& s : d->subscriptions)
      mosquitto_subscribe(d->mosq, nullptr, s.first.c_str(), s.second);
    // What was sent before the connection broke and never acknowledged goes again, then the
    // outbox, in order.
    std::vector<Message> again;
    for (auto& kv : d->in_flight) again.push_back(kv.second);
    d->in_flight.clear();
    again.insert(again.end(), d->outbox.begin(), d->outbox.end());
    d->outbox.clear();
    for (const Message& m : again) d->SendLocked(m);
    d->changed.notify_all();
  }
  static void OnDisconnect(mosquitto*, void* self, int) {
    auto* d = static_cast<Impl*>(self);
    std::lock_guard<std::mutex> lock(d->mutex);
    d->connected = false;
    d->changed.notify_all();
  }
  static void OnPublish(mosquitto*, void* self, int mid) {  // QoS 1: the broker's PUBACK
    auto* d = static_cast<Impl*>(self);
    std::lock_guard<std::mutex> lock(d->mutex);
    d->in_flight.erase(mid);
    d->changed.notify_all();
  }
  static void OnMessage(mosquitto*, void* self, const mosquitto_message* m) {
    auto* d = static_cast<Impl*>(self);
    if (d->on_message && m && m->topic)
      d->on_message(m->topic,
                    std::string(static_cast<const char*>(m->payload), std::size_t(m->payloadlen)));
  }
};

std::unique_ptr<MqttLink> MqttLink::Start(const MqttConfig& config, Handler on_message,
                                          std::string* error) {
  if (!config.IsValid(error)) return nullptr;
  EnsureLibrary();
  std::unique_ptr<MqttLink> link(new MqttLink);
  link->impl_ = std::make_unique<Impl>();
  Impl* d = link->impl_.get();
  d->config = config;
  d->on_message = std::move(on_message);
  d->mosq = mosquitto_new(config.client_id.empty() ? nullptr : config.client_id.c_str(),
                          config.clean_session, d);
  if (!d->mosq) {
    *error = "mqtt: cannot create a client";
    return nullptr;
  }
  mosquitto_threaded_set(d->mosq, true);  // our own network thread; Publish from any thread
  mosquitto_connect_callback_set(d->mosq, &Impl::OnConnect);
  mosquitto_disconnect_callback_set(d->mosq, &Impl::OnDisconnect);
  mosquitto_publish_callback_set(d->mosq, &Impl::OnPublish);
  mosquitto_message_callback_set(d->mosq, &Impl::OnMessage);
  // Connect in the background: a broker that is not up yet is retried with back-off.
  d->network = std::thread([d] { d->Run(); });
  return link;
}

MqttLink::~MqttLink() {
  if (!impl_ || !impl_->mosq) return;
  impl_->stop = true;
  mosquitto_disconnect(impl_->mosq);
  if (impl_->network.joinable()) impl_->network.join();
  mosquitto_destroy(impl_->mosq);
}

bool MqttLink::Subscribe(const std::string& topic, int qos, std::string* error) {
  if (qos < 0 || qos > 1) {
    *error = "mqtt: QoS 0 or 1";
    return false;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->subscriptions.emplace_back(topic, qos);
  if (impl_->connected) mosquitto_subscribe(impl_->mosq, nullptr, topic.c_str(), qos);
  return true;
}

bool MqttLink::Publish(const std::string& topic, const std::string& payload, int qos,
                       std::string* error) {
  if (qos < 0 || qos > 1) {
    *error = "mqtt: QoS 0 or 1";
    return false;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (qos == 1) {
    if (impl_->connected)
      impl_->SendLocked({topic, payload});
    else
      impl_->outbox.push_back({topic, payload});
    return true;
  }
  if (!impl_->connected) {
    *error = "mqtt: not connected (QoS 0 message dropped)";
    return false;
  }
  const int rc = mosquitto_publish(impl_->mosq, nullptr, topic.c_str(), int(payload.size()),
                                   payload.data(), 0, false);
  if (rc != MOSQ_ERR_SUCCESS) {
    *error = "mqtt: " + std::string(mosquitto_strerror(rc));
    return false;
  }
  return true;
}

bool MqttLink::WaitConnected(double timeout_s) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                 [&] { return impl_->connected; });
}

bool MqttLink::connected() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->connected;
}

std::size_t MqttLink::pending() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->in_flight.size() + impl_->outbox.size();
}

int MqttLink::reconnects() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return std::max(0, impl_->connects - 1);
}

}  // namespace pptrack
