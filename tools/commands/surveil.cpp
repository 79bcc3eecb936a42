// Cooperative surveillance (cooperative-surveillance.txt §2–§3) end to end:
//   `pptrack surveil`            one process, no broker (a laptop demo);
//   `pptrack bench surveil`      its figures over seeded trials;
//   `pptrack centre` / `robot`   the control centre and the robot as processes on an MQTT
//                                broker (with `pptrack fixedcam sim:surveil --mqtt` as the camera).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <thread>

#include "people/fixed_camera_detect.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/surveil/mqtt_link.hpp"
#include "pipeline/surveil/surveil_sim.hpp"
#include "tools/cli_common.hpp"
#include "tools/surveil_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {

bool ParseSurveilSpec(const std::string& spec, std::uint32_t* seed, std::string* error) {
  const std::string prefix = "sim:surveil";
  if (spec.rfind(prefix, 0) != 0) {
    *error = "'" + spec + "' is not sim:surveil[?seed=N]";
    return false;
  }
  std::string rest = spec.substr(prefix.size());
  *seed = 1;
  if (rest.empty()) return true;
  const std::string key = "?seed=";
  if (rest.rfind(key, 0) != 0) {
    *error = "'" + spec + "': the only parameter is seed (sim:surveil?seed=N)";
    return false;
  }
  rest = rest.substr(key.size());
  char* end = nullptr;
  const unsigned long v = std::strtoul(rest.c_str(), &end, 10);
  if (rest.empty() || *end != '\0' || v < 1 || v > 1000000) {
    *error = "'" + spec + "': seed must be an integer 1..1000000";
    return false;
  }
  *seed = std::uint32_t(v);
  return true;
}

bool ParseBroker(const std::string& text, MqttConfig* config, std::string* error) {
  const auto colon = text.rfind(':');
  config->host = colon == std::string::npos ? text : text.substr(0, colon);
  if (colon != std::string::npos) {
    const std::string port = text.substr(colon + 1);
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535) {
      *error = "--mqtt '" + text + "': the port must be 1..65535";
      return false;
    }
    config->port = int(p);
  }
  if (config->host.empty()) {
    *error = "--mqtt '" + text + "': no host (HOST[:PORT])";
    return false;
  }
  return config->IsValid(error);
}

void Pacer::WaitFor(double t_sim) const {
  if (!(pace > 0)) return;
  const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(t_sim / pace));
  std::this_thread::sleep_until(due);
}

Pacer Pacer::At(double start_at_unix_s, double pace) {
  Pacer p;
  p.pace = pace;
  p.start = std::chrono::steady_clock::now();
  if (start_at_unix_s > 0) {
    const double now_unix =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    p.start += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(start_at_unix_s - now_unix));
  }
  return p;
}

namespace {

/// Messages from the link's thread, taken by the main loop.
class Inbox {
 public:
  void Push(const std::string& topic, const std::string& payload) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.emplace_back(topic, payload);
    cv_.notify_one();
  }
  bool Pop(std::pair<std::string, std::string>* item, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [&] { return !items_.empty(); }))
      return false;
    *item = std::move(items_.front());
    items_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<std::string, std::string>> items_;
};

std::string TrialJson(const SurveilTrial& r) {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "{\"version\": 1, \"seed\": %u, \"handoffs\": %d, \"handoff_error_m\": %.3f, "
                "\"mean_handoff_error_m\": %.3f, \"first_handoff_t\": %.2f, \"found_t\": %.2f, "
                "\"time_to_find_s\": %.2f, \"found_right\": %s, \"frames_after\": %d, "
                "\"in_view\": %.3f, \"on_target\": %.3f, \"hidden_frames\": %d, "
                "\"hidden_in_view\": %.3f}\n",
                r.seed, r.handoffs, r.handoff_error_m, r.mean_handoff_error_m, r.first_handoff_t,
                r.found_t, r.time_to_find_s, r.found_right ? "true" : "false", r.frames_after,
                r.in_view, r.on_target, r.hidden_frames, r.hidden_in_view);
  return buf;
}

void PrintTrial(const SurveilTrial& r) {
  std::printf(
      "trial %2u: %2d hand-offs, localisation error %.2f m (mean %.2f), found %s at %.1f s, "
      "time to find %.1f s, in view %.0f %% / on target %.0f %% of %d frames after; hidden from "
      "the camera %d frames, in the robot's view in %.0f %% of them\n",
      r.seed, r.handoffs, r.handoff_error_m, r.mean_handoff_error_m,
      r.found_t < 0 ? "never" : (r.found_right ? "right" : "WRONG"), r.found_t, r.time_to_find_s,
      100 * r.in_view, 100 * r.on_target, r.frames_after, r.hidden_frames, 100 * r.hidden_in_view);
}

bool WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  return bool(f);
}

struct SurveilArgs {
  std::uint32_t seed = 1;
  int trials = 10;
  std::string out = "out/surveil";
  std::string video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  int hog_frames = 40;
};

// One real camera at its own resolution: the station (MOG2 blobs, contact points, Eq. 4 models)
// on every frame, and OpenCV's HOG people detector on the first frames, the same frames.
int CameraSpeed(const SurveilArgs& a) {
  std::string error;
  auto seq = ImageSequence::Open(a.video, GreyScaling{}, &error);
  if (!seq) {
    std::printf("camera speed: skipped (%s; Debian package opencv-doc has vtest.avi)\n",
                error.c_str());
    return 0;
  }
  cv::setNumThreads(1);           // one core for both, as the issue asks
  CameraCalibration calibration;  // the identity homography: the same work as a fitted one
  calibration.name = "video";
  CameraStation station(calibration, BlobConfig{});
  HogPeopleDetector hog;
  std::vector<double> ours, theirs;
  std::vector<CameraSighting> sightings;
  cv::Mat frame;
  int size_w = 0, size_h = 0;
  for (std::size_t i = 0; i < seq->size(); ++i) {
    if (!seq->ReadColour(i, &frame, &error)) {
      std::cerr << "pptrack bench surveil: " << error << "\n";
      return 1;
    }
    size_w = frame.cols, size_h = frame.rows;
    auto t0 = std::chrono::steady_clock::now();
    if (!station.Process(double(i) / 10.0, frame, &sightings, &error)) {
      std::cerr << "pptrack bench surveil: " << error << "\n";
      return 1;
    }
    ours.push_back(MsSince(t0));
    if (int(i) < a.hog_frames) {
      t0 = std::chrono::steady_clock::now();
      const auto boxes = hog.Detect(frame);
      theirs.push_back(MsSince(t0));
    }
  }
  std::vector<double> ours_first(ours.begin(), ours.begin() + std::ptrdiff_t(theirs.size()));
  std::printf(
      "camera speed on %s (%zu frames %dx%d, one core): station (MOG2 blobs + contact points + "
      "colour models) %.2f ms per frame median = %.0f frames/s; on the first %zu frames %.2f ms "
      "vs OpenCV's HOG people detector %.1f ms (ratio %.3f)\n",
      a.video.c_str(), ours.size(), size_w, size_h, Median(ours), 1000.0 / Median(ours),
      theirs.size(), Median(ours_first), Median(theirs), Median(ours_first) / Median(theirs));
  return 0;
}

int RunSurveil(const SurveilArgs& a) {
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) {
    std::cerr << "pptrack surveil: cannot create " << a.out << ": " << ec.message() << "\n";
    return 1;
  }
  const SurveilScene scene = MakeSurveilScene(a.seed);
  SurveilOptions o;
  o.strip_path = (fs::path(a.out) / "strip.png").string();
  o.frames_csv = (fs::path(a.out) / "frames.csv").string();
  SurveilTrial r;
  std::string error;
  if (!RunSurveilTrial(scene, o, &r, &error)) {
    std::cerr << "pptrack surveil: " << error << "\n";
    return 1;
  }
  PrintTrial(r);
  std::printf(
      "per frame: camera + centre %.2f ms, robot %.2f ms (rendering excluded)\n%s: "
      "result.json, frames.csv, strip.png (fixed camera | robot)\n",
      r.fixed_ms, r.robot_ms, a.out.c_str());
  if (!WriteText(fs::path(a.out) / "result.json", TrialJson(r))) {
    std::cerr << "pptrack surveil: cannot write " << a.out << "/result.json\n";
    return 1;
  }
  return 0;
}

int RunSurveilBench(const SurveilArgs& a) {
  if (a.trials < 1 || a.trials > 1000 || a.hog_frames < 1) {
    std::cerr << "pptrack bench surveil: --trials must be 1..1000, --hog-frames >= 1\n";
    return 2;
  }
  if (const int status = CameraSpeed(a); status != 0) return status;
  std::vector<double> errors, finds, views, hidden, fixed, robot;
  int right = 0;
  for (int k = 0; k < a.trials; ++k) {
    const SurveilScene scene = MakeSurveilScene(a.seed + std::uint32_t(k));
    SurveilTrial r;
    std::string error;
    if (!RunSurveilTrial(scene, SurveilOptions{}, &r, &error)) {
      std::cerr << "pptrack bench surveil: " << error << "\n";
      return 1;
    }
    PrintTrial(r);
    errors.push_back(r.handoff_error_m);
    fixed.push_back(r.fixed_ms);
    hidden.push_back(r.hidden_in_view);
    robot.push_back(r.robot_ms);
    if (r.found_t >= 0 && r.found_right) {
      ++right;
      finds.push_back(r.time_to_find_s);
      views.push_back(r.in_view);
    }
    std::fflush(stdout);
  }
  std::printf(
      "bench surveil: %d trials; found the intruder in %d; median hand-off localisation error "
      "%.2f m; median time to find %.1f s; median fraction in view after the find %.0f %%; while "
      "the camera cannot see the intruder the robot has it in view %.0f %% (median); per frame "
      "camera + centre %.2f ms, robot %.2f ms (median)\n",
      a.trials, right, Median(errors), finds.empty() ? -1.0 : Median(finds),
      views.empty() ? 0.0 : 100 * Median(views), 100 * Median(hidden), Median(fixed),
      Median(robot));
  return 0;
}

// --- the processes ----------------------------------------------------------------------------

struct ProcessArgs {
  std::string source = "sim:surveil", tags, mqtt = "127.0.0.1:1883", out = "out/robot";
  double pace = 1.0, start_at = 0, idle_s = 3.0, connect_s = 10.0;
  int cameras = 1;
};

std::unique_ptr<MqttLink> Connect(const std::string& who, const ProcessArgs& a,
                                  const std::vector<std::string>& topics, Inbox* inbox,
                                  std::string* error) {
  MqttConfig config;
  if (!ParseBroker(a.mqtt, &config, error)) return nullptr;
  config.client_id = "pptrack-" + who + "-" + std::to_string(::getpid());
  // A persistent session: while this process is away (the broker restarted, the network
  // dropped) the broker keeps the QoS 1 messages of its subscriptions for it.
  config.clean_session = false;
  auto link = MqttLink::Start(
      config, [inbox](const std::string& t, const std::string& p) { inbox->Push(t, p); }, error);
  if (!link) return nullptr;
  for (const auto& t : topics)
    if (!link->Subscribe(t, 1, error)) return nullptr;
  if (!link->WaitConnected(a.connect_s)) {
    *error = "no broker at " + a.mqtt + " within " + std::to_string(int(a.connect_s)) + " s";
    return nullptr;
  }
  std::fprintf(stderr, "pptrack %s: connected to %s\n", who.c_str(), a.mqtt.c_str());
  return link;
}

// Waits until the broker has every QoS 1 message, at most `timeout_s`.
bool Drain(const MqttLink& link, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (link.pending() > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return link.pending() == 0;
}

int RunCentre(const ProcessArgs& a) {
  std::string error;
  if (a.cameras < 1 || !(a.idle_s > 0) || !(a.connect_s > 0)) {
    std::cerr << "pptrack centre: --cameras >= 1, --idle > 0 and --wait > 0\n";
    return 2;
  }
  if (MqttConfig probe; !ParseBroker(a.mqtt, &probe, &error)) {
    std::cerr << "pptrack centre: " << error << "\n";
    return 2;
  }
  std::vector<TagFix> tags;
  if (!a.tags.empty()) {
    std::uint32_t seed = 0;
    if (a.tags.rfind("sim:", 0) == 0) {
      if (!ParseSurveilSpec(a.tags, &seed, &error)) {
        std::cerr << "pptrack centre: --tags " << error << "\n";
        return 2;
      }
      tags = SceneTagStream(MakeSurveilScene(seed));
    } else if (!ReadTagStream(a.tags, &tags, &error)) {
      std::cerr << "pptrack centre: " << error << "\n";
      return 1;
    }
  }
  Inbox inbox;
  auto link = Connect("centre", a, {MqttTopics::kDetections, MqttTopics::kTags}, &inbox, &error);
  if (!link) {
    std::cerr << "pptrack centre: " << error << "\n";
    return 1;
  }
  ControlCentre centre{CentreConfig{}};
  // One instant = every camera's message of one frame (or a later frame arriving first).
  std::map<long long, std::pair<double, std::vector<SightingsMessage>>> frames;
  int messages = 0, dropped = 0, handoffs = 0;
  auto decide = [&](double t, const std::vector<SightingsMessage>& ms) {
    std::vector<CameraSighting> all;
    for (const auto& m : ms) all.insert(all.end(), m.sightings.begin(), m.sightings.end());
    const auto h = centre.Update(t, all, TagsAt(tags, t, 1.5));
    if (!h) return;
    std::string e;
    if (!link->Publish(MqttTopics::kHandOff, HandOffToJson(*h), 1, &e))
      std::fprintf(stderr, "pptrack centre: hand-off kept for later: %s\n", e.c_str());
    ++handoffs;
    std::fprintf(stderr, "pptrack centre: hand-off t=%.1f s at (%.2f, %.2f)\n", h->t, h->xy.x(),
                 h->xy.y());
  };
  std::pair<std::string, std::string> item;
  while (inbox.Pop(&item, messages ? a.idle_s : a.connect_s + a.idle_s + 60)) {
    std::string e;
    if (item.first == MqttTopics::kTags) {
      TagFix f;
      if (!TagFixFromJson(item.second, &f, &e)) {
        ++dropped;
        std::fprintf(stderr, "pptrack centre: dropped a message on %s: %s\n", item.first.c_str(),
                     e.c_str());
        continue;
      }
      auto at = std::upper_bound(tags.begin(), tags.end(), f.t,
                                 [](double t, const TagFix& x) { return t < x.t; });
      tags.insert(at, f);
      continue;
    }
    SightingsMessage m;
    if (!SightingsFromJson(item.second, &m, &e)) {
      ++dropped;
      std::fprintf(stderr, "pptrack centre: dropped a message on %s: %s\n", item.first.c_str(),
                   e.c_str());
      continue;
    }
    ++messages;
    auto& slot = frames[m.frame];
    slot.first = m.t;
    slot.second.push_back(std::move(m));
    // Complete frames, and older frames once a later one is complete, in order.
    while (!frames.empty()) {
      auto first = frames.begin();
      const bool complete = int(first->second.second.size()) >= a.cameras;
      const bool overtaken =
          frames.size() > 1 && int(std::prev(frames.end())->second.second.size()) >= a.cameras;
      if (!complete && !overtaken) break;
      decide(first->second.first, first->second.second);
      frames.erase(first);
    }
  }
  for (const auto& [frame, slot] : frames) decide(slot.first, slot.second);
  const bool delivered = Drain(*link, 5.0);
  std::printf("centre: %d detection messages, %d dropped, %d hand-offs%s; %d reconnects\n",
              messages, dropped, handoffs, delivered ? "" : " (NOT all acknowledged)",
              link->reconnects());
  return delivered ? 0 : 1;
}

int RunRobot(const ProcessArgs& a) {
  std::string error;
  std::uint32_t seed = 1;
  if (!ParseSurveilSpec(a.source, &seed, &error) || !(a.pace >= 0) || !(a.connect_s > 0)) {
    std::cerr << "pptrack robot: " << (error.empty() ? "--pace >= 0 and --wait > 0" : error)
              << "\n";
    return 2;
  }
  if (MqttConfig probe; !ParseBroker(a.mqtt, &probe, &error)) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  const SurveilScene scene = MakeSurveilScene(seed);
  auto run =
      RobotRun::Create(scene, RobotConfig{}, (fs::path(a.out) / "frames.csv").string(), &error);
  if (!run) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 1;
  }
  Inbox inbox;
  auto link = Connect("robot", a, {MqttTopics::kHandOff}, &inbox, &error);
  if (!link) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 1;
  }
  const Pacer pacer = Pacer::At(a.start_at, a.pace);
  int dropped = 0, duplicates = 0;
  std::deque<HandOff> due;
  for (int f = 0; f < scene.frames; ++f) {
    const double t = f / scene.fps;
    pacer.WaitFor(t);
    std::pair<std::string, std::string> item;
    while (inbox.Pop(&item, 0.0)) {
      HandOff h;
      std::string e;
      if (!HandOffFromJson(item.second, &h, &e)) {
        ++dropped;
        std::fprintf(stderr, "pptrack robot: dropped a message on %s: %s\n", item.first.c_str(),
                     e.c_str());
        continue;
      }
      due.push_back(h);
    }
    // A hand-off from the robot's future (the camera's clock ahead of this one) waits until its
    // time: the robot acts on what the centre knew by now, as in one process.
    std::stable_sort(due.begin(), due.end(),
                     [](const HandOff& x, const HandOff& y) { return x.t < y.t; });
    while (!due.empty() && due.front().t <= t + 1e-6) {
      if (!run->Receive(due.front(), t)) {
        ++duplicates;
        std::fprintf(stderr, "pptrack robot: hand-off t=%.1f s received again, ignored\n",
                     due.front().t);
      }
      due.pop_front();
    }
    const RobotStep step = run->Frame(t);
    if (f % 10 == 0) {
      char status[256];
      std::snprintf(status, sizeof(status),
                    "{\"version\": 1, \"t\": %.2f, \"phase\": \"%s\", \"x\": %.3f, \"y\": %.3f, "
                    "\"yaw\": %.3f}",
                    t, RobotPhaseName(step.phase), run->pose().position.x(),
                    run->pose().position.y(), run->pose().yaw);
      std::string e;
      link->Publish(MqttTopics::kRobotStatus, status, 0, &e);  // QoS 0: the next one will come
    }
  }
  SurveilTrial r;
  if (!run->Finish(&r, &error)) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 1;
  }
  PrintTrial(r);
  std::printf(
      "robot: %d messages dropped, %d duplicate hand-offs ignored; %d reconnects; %s: "
      "result.json, frames.csv\n",
      dropped, duplicates, link->reconnects(), a.out.c_str());
  if (!WriteText(fs::path(a.out) / "result.json", TrialJson(r))) {
    std::cerr << "pptrack robot: cannot write " << a.out << "/result.json\n";
    return 1;
  }
  return 0;
}

}  // namespace

int RunFixedCamSim(const std::string& source, const std::string& mqtt, double pace, double start_at,
                   int frames) {
  std::string error;
  std::uint32_t seed = 1;
  if (!ParseSurveilSpec(source, &seed, &error) || !(pace >= 0) || frames < 0) {
    std::cerr << "pptrack fixedcam: " << (error.empty() ? "--pace >= 0, --frames >= 0" : error)
              << "\n";
    return 2;
  }
  const SurveilScene scene = MakeSurveilScene(seed);
  CameraStation camera(scene.calibration, BlobConfig{});
  if (!camera.WatchEmptyRoom(scene, &error)) {  // the empty room, watched before the trial
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  std::vector<CameraSighting> sightings;
  ProcessArgs a;
  a.mqtt = mqtt;
  std::unique_ptr<MqttLink> link;
  Inbox inbox;
  if (!mqtt.empty() && !(link = Connect("fixedcam", a, {}, &inbox, &error))) {
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  const Pacer pacer = Pacer::At(start_at, pace);
  const int n = frames ? std::min(frames, scene.frames) : scene.frames;
  int total = 0, unsent = 0;
  for (int f = 0; f < n; ++f) {
    const double t = f / scene.fps;
    const cv::Mat view = RenderFixedCamera(scene, t);
    pacer.WaitFor(t);
    if (!camera.Process(t, view, &sightings, &error)) {
      std::cerr << "pptrack fixedcam: frame " << f << ": " << error << "\n";
      return 1;
    }
    total += int(sightings.size());
    if (link) {
      SightingsMessage m{camera.name(), f, t, sightings};
      std::string e;
      unsent += !link->Publish(MqttTopics::kDetections, SightingsToJson(m), 0, &e);
    }
  }
  std::string where;
  if (link) where = ", published on " + mqtt;
  if (unsent) where += " (" + std::to_string(unsent) + " not sent: the broker was away)";
  std::printf("fixedcam %s: %d frames, %d sightings%s\n", source.c_str(), n, total, where.c_str());
  return 0;
}

void AddSurveilCommands(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<SurveilArgs>();
  CLI::App* cmd = app->add_subcommand(
      "surveil",
      "Cooperative surveillance in one process: corner camera → centre → robot (no broker)");
  cmd->add_option("--seed", args->seed, "the trial (people, walks, robot start)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunSurveil(*args); });

  auto pargs = std::make_shared<ProcessArgs>();
  CLI::App* centre = app->add_subcommand(
      "centre", "The control centre on an MQTT broker: detections + tags in, hand-offs out");
  centre->add_option("--mqtt", pargs->mqtt, "broker HOST[:PORT]")->capture_default_str();
  centre->add_option("--tags", pargs->tags,
                     "tag stream: FILE (t, tag, x, y) or sim:surveil?seed=N");
  centre->add_option("--cameras", pargs->cameras, "cameras reporting each frame")
      ->capture_default_str();
  centre->add_option("--idle", pargs->idle_s, "stop this long after the last message [s]")
      ->capture_default_str();
  centre->add_option("--wait", pargs->connect_s, "give up when no broker answers this long [s]")
      ->capture_default_str();
  centre->callback([pargs, exit_code] { *exit_code = RunCentre(*pargs); });

  auto rargs = std::make_shared<ProcessArgs>();
  CLI::App* robot = app->add_subcommand(
      "robot", "The robot on an MQTT broker: hand-offs in, BFS, search, colour filter, status out");
  robot->add_option("source", rargs->source, "the world: sim:surveil?seed=N")
      ->capture_default_str();
  robot->add_option("--mqtt", rargs->mqtt, "broker HOST[:PORT]")->capture_default_str();
  robot->add_option("--pace", rargs->pace, "simulated seconds per second (0: as fast as it can)")
      ->capture_default_str();
  robot->add_option("--start-at", rargs->start_at,
                    "Unix time [s] at which the simulated clock is 0 (default: now)");
  robot->add_option("--out", rargs->out, "output directory")->capture_default_str();
  robot->add_option("--wait", rargs->connect_s, "give up when no broker answers this long [s]")
      ->capture_default_str();
  robot->callback([rargs, exit_code] { *exit_code = RunRobot(*rargs); });
}

void AddSurveilBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<SurveilArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "surveil", "Seeded surveillance trials: hand-off error, time to find, fraction in view");
  cmd->add_option("--trials", args->trials, "trials (seeds from --seed on)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "first seed")->capture_default_str();
  cmd->add_option("--video", args->video, "the camera-speed part's video")->capture_default_str();
  cmd->add_option("--hog-frames", args->hog_frames, "frames OpenCV's HOG is timed on")
      ->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunSurveilBench(*args); });
}

}  // namespace pptrack::cli
