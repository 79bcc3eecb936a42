#pragma once
// A real Mosquitto broker for the tests, on 127.0.0.1 on a free port.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

extern char** environ;

namespace pptrack {

inline const char* const kBroker = "/usr/sbin/mosquitto";

inline int FreePort() {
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

}  // namespace pptrack
