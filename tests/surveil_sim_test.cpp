// Cooperative surveillance end to end (cooperative-surveillance.txt §2–§3): the simulated room,
// the control centre's decisions, the robot's viewing location, a whole trial in one process,
// and the same trial as three processes on a real Mosquitto broker.
#include "pipeline/surveil/surveil_sim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "pipeline/stop.hpp"
#include "pipeline/surveil/mqtt_link.hpp"
#include "pipeline/surveil/processes.hpp"
#include "tests/mqtt_broker.hpp"

namespace pptrack {
namespace {

ColorHistogram Model(int bin) {
  ColorHistogram h;
  h.bins[std::size_t(bin)] = 0.7f;
  h.bins[std::size_t(bin + 1)] = 0.3f;
  h.mass = 1;
  return h;
}

CameraSighting At(float x, float y, int bin, float aspect = 3.0f) {
  CameraSighting s;
  s.camera = "corner";
  s.box = {100, 50, 30, 30 * aspect};
  s.xy = {x, y};
  s.model = Model(bin);
  return s;
}

TEST(SurveilScene, CalibrationLocalisesTheFloorAndThePartitionHidesTheIntruder) {
  const SurveilScene s = MakeSurveilScene(1);
  // The fitted homography maps the camera's view of floor points back within a few cm.
  const Eigen::Isometry3f T = s.T_world_fixed.inverse();
  for (const Eigen::Vector2f& p : {Eigen::Vector2f(3, 2), Eigen::Vector2f(4.5, 3.5)}) {
    const Eigen::Vector2f uv =
        s.fixed_sensor.intrinsics.Project(T * Eigen::Vector3f(p.x(), p.y(), 0));
    EXPECT_LT((s.calibration.homography.ToMap({uv.x(), uv.y()}) - p).norm(), 0.08f);
  }
  // At 2 s the intruder is in the corner camera's view; at 30 s behind the partition.
  const auto visible = [&](double t) {
    const SimRender r = RenderWorld(s.world.WorldAt(t), s.fixed_sensor, s.T_world_fixed, 1);
    return r.people[0].VisibleFraction();
  };
  EXPECT_GT(visible(2.0), 0.8f);
  EXPECT_EQ(visible(30.0), 0.0f);
  // Tags for the two authorised people only, every 0.5 s.
  const std::vector<TagFix> tags = SceneTagStream(s);
  ASSERT_FALSE(tags.empty());
  for (const auto& f : tags) EXPECT_NE(f.tag, "");
  EXPECT_EQ(TagsAt(tags, 10.0, 1.0).size(), 2u);
}

TEST(ControlCentre, HandsOffAConfirmedIntruderNotATaggedPersonAndTheLastSightingOnce) {
  CentreConfig c;
  ControlCentre centre(c);
  const std::vector<TagFix> tags = {{0.0, "tag-1", {2.0f, 2.0f}}};
  std::vector<double> sent;
  std::vector<Eigen::Vector2f> where;
  for (int f = 0; f < 40; ++f) {
    const double t = f * 0.1;
    std::vector<CameraSighting> s = {At(2.1f, 2.0f, 3)};              // tagged
    if (t < 3.0) s.push_back(At(5.0f + 0.07f * f, 4.0f, 10));         // the intruder walks
    if (f == 12) s.push_back(At(5.0f + 0.07f * f + 0.3f, 4.0f, 20));  // someone else, beside
    const auto h = centre.Update(t, s, tags);
    if (h) sent.push_back(t), where.push_back(h->xy);
  }
  // Confirmed after 5 frames (t = 0.4), again each second while seen, once when lost (3.5).
  ASSERT_EQ(sent.size(), 4u);
  EXPECT_NEAR(sent[0], 0.4, 1e-6);
  EXPECT_NEAR(sent[1], 1.4, 1e-6);
  EXPECT_NEAR(sent[2], 2.4, 1e-6);
  EXPECT_NEAR(sent[3], 3.4, 1e-6);
  EXPECT_NEAR(where[3].x(), 5.0f + 0.07f * 29, 1e-4) << "the last sighting (t = 2.9)";
  for (const auto& w : where) EXPECT_GT(w.x(), 4.0f) << "never the tagged person";
  // Someone of other colours where the intruder was is not the intruder's continuation.
  ControlCentre other(c);
  int handed = 0;
  for (int f = 0; f < 20; ++f) {
    const double t = f * 0.1;
    const int bin = f < 6 ? 10 : 25;
    handed += bool(other.Update(t, {At(5.0f, 4.0f, bin)}, {}));
  }
  EXPECT_EQ(handed, 2) << "the first at confirmation, the second when it went out of view";
  CentreConfig bad;
  bad.confirm_frames = 0;
  std::string e;
  EXPECT_FALSE(bad.IsValid(&e));
}

// The centre as a process, its broker unreachable all along (a link to a port nobody listens
// on) and one of its two cameras silent: it hands off with the camera that reports, while the
// run goes on (not only at its end), says which are silent, and waits for the broker instead of
// taking the outage for the end of the stream. A stop ends it.
TEST(CentreProcess, HandsOffWithTheCamerasThatReportAndRidesOutAnOutage) {
  MqttConfig config;
  config.port = FreePort();
  std::string error;
  auto link = MqttLink::Start(config, nullptr, &error);
  ASSERT_TRUE(link) << error;
  Inbox inbox;
  std::mutex m;
  std::vector<std::string> log;
  const auto logged = [&](const std::string& what) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& line : log)
      if (line.find(what) != std::string::npos) return true;
    return false;
  };
  CentreConfig c;
  ControlCentre centre(c);
  CentreProcessOptions o;
  o.cameras = 2;
  o.idle_s = o.first_wait_s = 0.2;  // far shorter than the outage
  CentreProcessSummary summary;
  std::atomic<bool> returned{false};
  std::thread run([&] {
    summary = RunCentreProcess(centre, {}, inbox, *link, o, [&](const std::string& line) {
      std::lock_guard<std::mutex> l(m);
      log.push_back(line);
    });
    returned = true;
  });
  for (int f = 0; f < 30; ++f) {  // camera "corner" alone: the intruder walks for 3 s
    SightingsMessage msg{"corner", f, f * 0.1, {At(5.0f + 0.07f * f, 4.0f, 10)}};
    inbox.Push(MqttTopics::kDetections, SightingsToJson(msg));
  }
  for (int k = 0; k < 200 && !logged("hand-off t="); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(logged("hand-off t=0.4 s")) << "confirmed after 5 frames, with one camera";
  EXPECT_TRUE(logged("1 of 2 cameras silent; handing off with corner"));
  for (int k = 0; k < 200 && !logged("the broker is unreachable"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(logged("the broker is unreachable; waiting for it to come back"));
  // Still waiting, many idle periods later: only a stop ends it.
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_FALSE(returned) << "it returned during the outage";
  RequestStop();
  run.join();
  EXPECT_EQ(summary.messages, 30);
  EXPECT_GE(summary.handoffs, 3);
}

// A hand-off far off the floor (1e30 m overflowed the error into inf, 1e39 the float) is refused.
TEST(HandOffMessage, PositionsOffAnyFloorAreRefused) {
  HandOff h;
  h.t = 1.0;
  h.xy = {2.0f, 3.0f};
  h.camera = "corner";
  h.model = Model(10);
  std::string json = HandOffToJson(h), error;
  HandOff back;
  ASSERT_TRUE(HandOffFromJson(json, &back, &error)) << error;
  for (const char* x : {"1e30", "1e39", "-20000"}) {
    nlohmann::json j = nlohmann::json::parse(json);
    j["x"] = std::stod(x);
    EXPECT_FALSE(HandOffFromJson(j.dump(), &back, &error)) << x;
    EXPECT_NE(error.find("\"x\" is out of range"), std::string::npos) << error;
  }
}

TEST(SurveilRobot, ViewingLocationSeesTheGoalAroundAWall) {
  // A 6 × 4 m room, a wall from the top down to the middle at x = 3; the goal behind it.
  Grid2D floor(GridGeometry{0.1f, {0, 0}, 60, 40}, Cell::kFree);
  for (int y = 15; y < 40; ++y) floor.at({30, y}) = Cell::kOccupied;
  for (int x = 0; x < 60; ++x) floor.at({x, 0}) = floor.at({x, 39}) = Cell::kOccupied;
  for (int y = 0; y < 40; ++y) floor.at({0, y}) = floor.at({59, y}) = Cell::kOccupied;
  std::string e;
  auto robot = SurveilRobot::Create(RobotConfig{}, floor, 1, &e);
  ASSERT_TRUE(robot) << e;
  const Eigen::Vector2f from(1.0f, 3.0f), goal(4.5f, 3.0f);
  Eigen::Vector2f place;
  Plan plan;
  ASSERT_TRUE(robot->ViewingLocation(from, goal, {}, &place, &plan));
  const float d = (place - goal).norm();
  EXPECT_GE(d, 2.0f);
  EXPECT_LE(d, 3.05f);
  EXPECT_TRUE(plan.reachable);
  // It sees the goal: the straight line does not cross the wall (x = 3, y >= 1.5).
  const float s = (3.05f - place.x()) / (goal.x() - place.x());
  if (s > 0 && s < 1) {
    EXPECT_LT(place.y() + s * (goal.y() - place.y()), 1.55f);
  }
  // Excluding it gives another place at least 1 m away.
  Eigen::Vector2f second;
  ASSERT_TRUE(robot->ViewingLocation(from, goal, {place}, &second, &plan));
  EXPECT_GE((second - place).norm(), 1.0f);
  RobotConfig bad;
  bad.view_max_m = 1.0f;
  EXPECT_FALSE(SurveilRobot::Create(bad, floor, 1, &e));
}

TEST(SurveilTrial, TheRobotFindsTheHandedOverIntruderBehindThePartitionAndKeepsItInView) {
  const SurveilScene scene = MakeSurveilScene(5);
  SurveilTrial r;
  std::string e;
  ASSERT_TRUE(RunSurveilTrial(scene, SurveilOptions{}, &r, &e)) << e;
  std::printf(
      "hand-offs %d, error %.2f m, found at %.1f s (%s), in view %.2f, on target %.2f, "
      "hidden %d frames, in view %.2f of them\n",
      r.handoffs, r.handoff_error_m, r.found_t, r.found_right ? "right" : "wrong", r.in_view,
      r.on_target, r.hidden_frames, r.hidden_in_view);
  EXPECT_GE(r.handoffs, 3);
  EXPECT_LT(r.handoff_error_m, 0.5);
  ASSERT_GE(r.found_t, 0) << "never found";
  EXPECT_TRUE(r.found_right);
  EXPECT_GE(r.in_view, 0.7) << "bench surveil, trial 5: 0.84";
  EXPECT_GE(r.on_target, 0.7) << "0.79";
  // The point of the hand-off: while the corner camera cannot see the intruder, the robot can.
  EXPECT_GT(r.hidden_frames, 200);
  EXPECT_GE(r.hidden_in_view, 0.7) << "0.89";
}

TEST(SurveilMessages, DetectionsAndTagsRoundTripAndBadOnesAreRefused) {
  SightingsMessage m{"corner", 7, 0.7, {At(1.5f, 2.5f, 4)}};
  SightingsMessage back;
  std::string e;
  ASSERT_TRUE(SightingsFromJson(SightingsToJson(m), &back, &e)) << e;
  EXPECT_EQ(back.camera, "corner");
  EXPECT_EQ(back.frame, 7);
  ASSERT_EQ(back.sightings.size(), 1u);
  EXPECT_FLOAT_EQ(back.sightings[0].xy.y(), 2.5f);
  EXPECT_FLOAT_EQ(back.sightings[0].model.bins[4], 0.7f);
  nlohmann::json j = nlohmann::json::parse(SightingsToJson(m));
  j["version"] = 2;
  EXPECT_FALSE(SightingsFromJson(j.dump(), &back, &e));
  EXPECT_NE(e.find("version 2"), std::string::npos) << e;
  j["version"] = 1;
  j["sightings"][0]["box"][2] = -1;
  EXPECT_FALSE(SightingsFromJson(j.dump(), &back, &e));
  EXPECT_FALSE(SightingsFromJson("{\"version\": 1, \"t\": 1", &back, &e));
  TagFix f{2.5, "tag-1", {1.0f, 2.0f}}, g;
  ASSERT_TRUE(TagFixFromJson(TagFixToJson(f), &g, &e)) << e;
  EXPECT_EQ(g.tag, "tag-1");
  EXPECT_FALSE(
      TagFixFromJson("{\"version\": 1, \"t\": 1, \"tag\": \"\", \"x\": 0, \"y\": 0}", &g, &e));
}

// --- three processes on a broker ------------------------------------------------------------

pid_t Spawn(const std::string& command, const std::string& log) {
  const std::string sh = "exec " + command + " > " + log + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", sh.c_str(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    return -1;
  return pid;
}

// The exit status, or -1 when it did not end within `seconds` (then it is killed).
int WaitExit(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The three processes on one broker; with `outage`, the broker is stopped for 2 s in the middle
// of the intruder's walk and started again: the processes reconnect, and every hand-off the
// centre sent reaches the robot (QoS 1, persistent sessions).
/// A scratch folder of the test's own, named for the broker's port.
std::string ScratchDir(const std::string& name, int port) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  return (std::filesystem::path(tmp ? tmp : "/tmp") / (name + "_" + std::to_string(port))).string();
}

void RunProcesses(bool outage) {
  if (!std::filesystem::exists(kBroker))
    GTEST_SKIP() << kBroker << " absent (Debian package mosquitto; scripts/setup installs it)";
  const int port = FreePort();
  Broker broker(port);
  broker.Start();
  const std::string dir = ScratchDir("surveil", port);
  std::filesystem::create_directories(dir);
  const std::string bin = PPTRACK_BIN, mqtt = "127.0.0.1:" + std::to_string(port);
  const double pace = outage ? 2 : 4;  // simulated seconds per second
  const pid_t centre =
      Spawn(bin + " centre --mqtt " + mqtt + " --idle 6 --tags 'sim:surveil?seed=5'",
            dir + "/centre.log");
  // Simulated time runs `pace` × the wall clock from a start all three agree on.
  const double start =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() +
      8.0;  // time to start and subscribe, also under the sanitizers
  char clock[64];
  std::snprintf(clock, sizeof(clock), " --pace %g --start-at %.3f", pace, start);
  const pid_t robot =
      Spawn(bin + " robot 'sim:surveil?seed=5' --mqtt " + mqtt + clock + " --out " + dir + "/robot",
            dir + "/robot.log");
  ASSERT_GT(centre, 0);
  ASSERT_GT(robot, 0);
  // Malformed and wrong-version messages on both topics are logged and dropped.
  std::string e;
  MqttConfig config;
  config.port = port;
  auto link = MqttLink::Start(
      config, [](const std::string&, const std::string&) {}, &e);
  ASSERT_TRUE(link) << e;
  ASSERT_TRUE(link->WaitConnected(10));
  // Both have subscribed once they say they are connected (slow to start under the sanitizers).
  for (int k = 0; k < 1200; ++k) {
    if (Slurp(dir + "/centre.log").find("connected to") != std::string::npos &&
        Slurp(dir + "/robot.log").find("connected to") != std::string::npos)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  link->Publish(MqttTopics::kHandOff, "{not json", 1, &e);
  link->Publish(MqttTopics::kHandOff, "{\"version\": 9, \"t\": 0, \"x\": 0, \"y\": 0}", 1, &e);
  link->Publish(MqttTopics::kDetections, "{\"version\": 1, \"t\": \"soon\"}", 1, &e);
  const pid_t camera =
      Spawn(bin + " fixedcam 'sim:surveil?seed=5' --mqtt " + mqtt + clock, dir + "/fixedcam.log");
  ASSERT_GT(camera, 0);
  for (int k = 0; k < 250 && link->pending() > 0; ++k)  // the broker has the bad messages
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(link->pending(), 0u);
  if (outage) {
    link.reset();
    // Simulated 6–10 s: the intruder walks across the camera's view, hand-offs every second.
    std::this_thread::sleep_until(std::chrono::system_clock::time_point(
        std::chrono::duration_cast<std::chrono::system_clock::duration>(
            std::chrono::duration<double>(start + 6.0 / pace))));
    broker.Stop();
    std::this_thread::sleep_for(std::chrono::seconds(2));
    broker.Start();
  }
  EXPECT_EQ(WaitExit(camera, 200), 0) << Slurp(dir + "/fixedcam.log");
  EXPECT_EQ(WaitExit(robot, 200), 0) << Slurp(dir + "/robot.log");
  EXPECT_EQ(WaitExit(centre, 30), 0) << Slurp(dir + "/centre.log");
  const std::string centre_log = Slurp(dir + "/centre.log"), robot_log = Slurp(dir + "/robot.log");
  std::printf("%s%s", centre_log.c_str(), robot_log.c_str());
  EXPECT_NE(centre_log.find("dropped a message on pptrack/detections"), std::string::npos);
  EXPECT_NE(robot_log.find("dropped a message on pptrack/handoff: hand-off: not a JSON"),
            std::string::npos);
  EXPECT_NE(robot_log.find("version 9"), std::string::npos);
  const nlohmann::json r = nlohmann::json::parse(Slurp(dir + "/robot/result.json"), nullptr, false);
  ASSERT_TRUE(r.is_object()) << robot_log;
  // Every hand-off the centre sent arrived (counted once each: the robot counts what it took).
  int sent = -1;
  const auto at = centre_log.find("detection messages");
  if (at != std::string::npos) {
    const auto comma = centre_log.find(" dropped, ", at);
    if (comma != std::string::npos) sent = std::atoi(centre_log.c_str() + comma + 10);
  }
  EXPECT_GE(sent, 3);
  EXPECT_EQ(r["handoffs"].get<int>(), sent) << "no hand-off lost";
  if (outage) {
    EXPECT_NE(robot_log.find("reconnects"), std::string::npos);
    EXPECT_EQ(robot_log.find("; 0 reconnects"), std::string::npos) << "the robot reconnected";
    EXPECT_EQ(centre_log.find("; 0 reconnects"), std::string::npos) << "the centre reconnected";
  }
  EXPECT_LT(r["handoff_error_m"].get<double>(), 0.5);
  // Found (the first find may be someone else: the processes' timing differs from run to run,
  // and a wrong find is corrected by the hand-off check — what counts is the fractions).
  EXPECT_GE(r["found_t"].get<double>(), 0);
  if (!outage) {  // which frames an outage loses depends on the machine's timing
    EXPECT_GE(r["in_view"].get<double>(), 0.6) << "the in-process trial: 0.84";
    EXPECT_GE(r["hidden_in_view"].get<double>(), 0.6) << "the in-process trial: 0.89";
  }
  std::filesystem::remove_all(dir);
}

TEST(SurveilProcesses, CameraCentreAndRobotOverABrokerFindTheIntruder) { RunProcesses(false); }

TEST(SurveilProcesses, ABrokerThatGoesAwayMidRunLosesNoHandOff) { RunProcesses(true); }

// SIGTERM ends the robot after the frame in hand: frames.csv is whole rows (it was cut at a
// 4096-byte buffer) and result.json is written.
TEST(SurveilProcesses, TheRobotStopsOnSigtermWithItsFilesWhole) {
  if (!std::filesystem::exists(kBroker))
    GTEST_SKIP() << kBroker << " absent (Debian package mosquitto; scripts/setup installs it)";
  const int port = FreePort();
  Broker broker(port);
  broker.Start();
  const std::string dir = ScratchDir("robot_term", port);
  std::filesystem::remove_all(dir);
  const pid_t robot =
      Spawn(std::string(PPTRACK_BIN) + " robot 'sim:surveil?seed=5' --mqtt 127.0.0.1:" +
                std::to_string(port) + " --pace 1 --out " + dir,
            dir + ".log");
  ASSERT_GT(robot, 0);
  for (int k = 0; k < 600 && Slurp(dir + "/frames.csv").size() < 5000; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GE(Slurp(dir + "/frames.csv").size(), 5000u) << Slurp(dir + ".log");
  kill(robot, SIGTERM);
  EXPECT_EQ(WaitExit(robot, 60), 128 + SIGTERM) << Slurp(dir + ".log");
  EXPECT_NE(Slurp(dir + ".log").find("stopped by SIGTERM"), std::string::npos)
      << Slurp(dir + ".log");
  const std::string csv = Slurp(dir + "/frames.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::istringstream rows(csv);
  std::string header;
  std::getline(rows, header);
  const auto commas = std::count(header.begin(), header.end(), ',');
  for (std::string row; std::getline(rows, row);)
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), commas) << row;
  EXPECT_TRUE(nlohmann::json::parse(Slurp(dir + "/result.json"), nullptr, false).is_object());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pptrack
