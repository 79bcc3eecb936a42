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

#include "pipeline/mqtt_link.hpp"

extern char** environ;

namespace pptrack {
namespace {

const char* kBroker = "/usr/sbin/mosquitto";

int FreePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  close(s);
  return ntohs(a.sin_port);
}

// A broker with persistence (its sessions and queued QoS 1 messages survive a restart).
class Broker {
 public:
  explicit Broker(int port) : port_(port) {
    dir_ = std::filesystem::temp_directory_path() / ("pptrack_mqtt_" + std::to_string(port));
    std::filesystem::create_directories(dir_);
    // Run as root, mosquitto drops to its own user, who must be able to write the database.
    std::filesystem::permissions(dir_, std::filesystem::perms::all);
    std::ofstream(dir_ / "mosquitto.conf")
        << "listener " << port << " 127.0.0.1\nallow_anonymous true\npersistence true\n"
        << "persistence_location " << dir_.string() << "/\nlog_dest none\n";
  }
  ~Broker() {
    Stop();
    std::filesystem::remove_all(dir_);
  }
  void Start() {
    const std::string conf = (dir_ / "mosquitto.conf").string();
    const char* argv[] = {kBroker, "-c", conf.c_str(), nullptr};
    ASSERT_EQ(posix_spawn(&pid_, kBroker, nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  }
  void Stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);  // mosquitto saves its persistence file on the way out
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  int port_;
  pid_t pid_ = -1;
  std::filesystem::path dir_;
};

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
