// The MQTT link against a real Mosquitto broker the test starts on 127.0.0.1 on a free port:
// messages flow, a broker that goes away and comes back loses no QoS 1 hand-off.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "pipeline/surveil/mqtt_link.hpp"
#include "tests/mqtt_broker.hpp"

extern char** environ;

namespace pptrack {
namespace {

struct Inbox {
  std::mutex m;
  std::multiset<std::string> payloads;
  void Add(const std::string& p) {
    std::lock_guard<std::mutex> l(m);
    payloads.insert(p);
  }
  std::size_t Distinct() {
    std::lock_guard<std::mutex> l(m);
    return std::set<std::string>(payloads.begin(), payloads.end()).size();
  }
};

bool WaitFor(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

TEST(MqttLink, DeliversAndLosesNoQos1MessageWhenTheBrokerRestarts) {
  if (!std::filesystem::exists(kBroker))
    GTEST_SKIP() << kBroker << " absent (Debian package mosquitto; scripts/setup installs it)";
  const int port = FreePort();
  Broker broker(port);
  broker.Start();
  Inbox inbox;
  std::string error;
  MqttConfig sub_config;
  sub_config.port = port;
  sub_config.client_id = "pptrack-test-robot";
  sub_config.clean_session = false;  // the broker keeps its QoS 1 messages while it is away
  auto robot = MqttLink::Start(
      sub_config, [&](const std::string&, const std::string& p) { inbox.Add(p); }, &error);
  ASSERT_TRUE(robot) << error;
  ASSERT_TRUE(robot->Subscribe(MqttTopics::kHandOff, 1, &error)) << error;
  MqttConfig pub_config;
  pub_config.port = port;
  auto centre = MqttLink::Start(pub_config, nullptr, &error);
  ASSERT_TRUE(centre) << error;
  ASSERT_TRUE(robot->WaitConnected(10)) << "broker on port " << port;
  ASSERT_TRUE(centre->WaitConnected(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the subscription lands
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(centre->Publish(MqttTopics::kHandOff, "handoff " + std::to_string(i), 1, &error));
  ASSERT_TRUE(WaitFor([&] { return inbox.Distinct() == 5; }, 10)) << inbox.Distinct();

  // The broker goes away: QoS 1 messages wait in the centre's outbox; QoS 0 ones are refused.
  broker.Stop();
  ASSERT_TRUE(WaitFor([&] { return !centre->connected(); }, 10));
  for (int i = 5; i < 10; ++i)
    ASSERT_TRUE(centre->Publish(MqttTopics::kHandOff, "handoff " + std::to_string(i), 1, &error));
  EXPECT_FALSE(centre->Publish(MqttTopics::kRobotStatus, "{}", 0, &error));
  EXPECT_NE(error.find("not connected"), std::string::npos) << error;
  EXPECT_EQ(centre->pending(), 5u);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  broker.Start();  // back on the same port: both links reconnect with back-off
  ASSERT_TRUE(WaitFor([&] { return inbox.Distinct() == 10; }, 30))
      << "received " << inbox.Distinct() << " of 10; centre pending " << centre->pending();
  EXPECT_TRUE(WaitFor([&] { return centre->pending() == 0; }, 10));
  EXPECT_GE(centre->reconnects(), 1);
  EXPECT_GE(robot->reconnects(), 1);
}

TEST(MqttLink, ABrokerThatIsNotThereIsWaitedForAndABadConfigRefused) {
  MqttConfig c;
  c.port = FreePort();  // nobody listens
  std::string error;
  auto link = MqttLink::Start(c, nullptr, &error);
  ASSERT_TRUE(link) << error;
  EXPECT_FALSE(link->WaitConnected(0.5));
  EXPECT_TRUE(link->Publish(MqttTopics::kHandOff, "kept", 1, &error));
  EXPECT_EQ(link->pending(), 1u);
  MqttConfig bad;
  bad.port = 0;
  EXPECT_FALSE(MqttLink::Start(bad, nullptr, &error));
  EXPECT_NE(error.find("port"), std::string::npos) << error;
  bad = MqttConfig{};
  bad.clean_session = false;
  EXPECT_FALSE(MqttLink::Start(bad, nullptr, &error));
  EXPECT_NE(error.find("client id"), std::string::npos) << error;
}

}  // namespace
}  // namespace pptrack
