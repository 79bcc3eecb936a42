#include "pipeline/surveil/processes.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "pipeline/image_run.hpp"
#include "pipeline/stop.hpp"

namespace pptrack {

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

bool Pacer::WaitFor(double t_sim) const {
  if (!(pace > 0)) return !StopRequested();
  const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(t_sim / pace));
  while (!StopRequested() && std::chrono::steady_clock::now() < due)  // a stop within 0.1 s
    std::this_thread::sleep_until(
        std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
  return !StopRequested();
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

void Inbox::Push(const std::string& topic, const std::string& payload) {
  std::lock_guard<std::mutex> lock(mutex_);
  items_.emplace_back(topic, payload);
  cv_.notify_one();
}

bool Inbox::Pop(std::pair<std::string, std::string>* item, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(timeout_s));
  while (items_.empty() && !StopRequested() && std::chrono::steady_clock::now() < until)
    cv_.wait_until(
        lock, std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
  if (items_.empty()) return false;
  *item = std::move(items_.front());
  items_.pop_front();
  return true;
}

std::unique_ptr<MqttLink> ConnectProcess(const std::string& who, const std::string& broker,
                                         double connect_s, const std::vector<std::string>& topics,
                                         Inbox* inbox, const ProcessLog& log, std::string* error) {
  MqttConfig config;
  if (!ParseBroker(broker, &config, error)) return nullptr;
  config.client_id = "pptrack-" + who + "-" + std::to_string(::getpid());
  // A persistent session: while this process is away (the broker restarted, the network
  // dropped) the broker keeps the QoS 1 messages of its subscriptions for it.
  config.clean_session = false;
  auto link = MqttLink::Start(
      config, [inbox](const std::string& t, const std::string& p) { inbox->Push(t, p); }, error);
  if (!link) return nullptr;
  for (const auto& t : topics)
    if (!link->Subscribe(t, 1, error)) return nullptr;
  if (!link->WaitConnected(connect_s)) {
    *error = "no broker at " + broker + " within " + std::to_string(int(connect_s)) + " s";
    return nullptr;
  }
  log("connected to " + broker);
  return link;
}

bool DrainLink(const MqttLink& link, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (link.pending() > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return link.pending() == 0;
}

CentreProcessSummary RunCentreProcess(ControlCentre& centre, std::vector<TagFix> tags, Inbox& inbox,
                                      MqttLink& link, const CentreProcessOptions& options,
                                      const ProcessLog& log) {
  CentreProcessSummary s;
  // One instant = every camera's message of one frame (or a later frame arriving first).
  std::map<long long, std::pair<double, std::vector<SightingsMessage>>> frames;
  auto decide = [&](double t, const std::vector<SightingsMessage>& ms) {
    std::vector<CameraSighting> all;
    for (const auto& m : ms) all.insert(all.end(), m.sightings.begin(), m.sightings.end());
    const auto h = centre.Update(t, all, TagsAt(tags, t, 1.5));
    if (!h) return;
    std::string e;
    if (!link.Publish(MqttTopics::kHandOff, HandOffToJson(*h), 1, &e))
      log("hand-off kept for later: " + e);
    ++s.handoffs;
    char line[128];
    std::snprintf(line, sizeof(line), "hand-off t=%.1f s at (%.2f, %.2f)", h->t, h->xy.x(),
                  h->xy.y());
    log(line);
  };
  std::pair<std::string, std::string> item;
  std::set<std::string> reporting;  // cameras heard from
  double newest_t = -1e300;
  bool said_silent = false, said_outage = false;
  for (;;) {
    if (!inbox.Pop(&item, s.messages ? options.idle_s : options.first_wait_s)) {
      if (StopRequested()) break;
      // The idle time counts only while the broker is there: an outage is ridden out (the
      // broker keeps this session's messages), the end of the cameras' stream is not.
      if (!link.connected()) {
        if (!said_outage) log("the broker is unreachable; waiting for it to come back");
        said_outage = true;
        continue;
      }
      break;
    }
    if (said_outage && link.connected()) {
      log("the broker is back");
      said_outage = false;
    }
    std::string e;
    if (item.first == MqttTopics::kTags) {
      TagFix f;
      if (!TagFixFromJson(item.second, &f, &e)) {
        ++s.dropped;
        log("dropped a message on " + item.first + ": " + e);
        continue;
      }
      auto at = std::upper_bound(tags.begin(), tags.end(), f.t,
                                 [](double t, const TagFix& x) { return t < x.t; });
      tags.insert(at, f);
      continue;
    }
    SightingsMessage m;
    if (!SightingsFromJson(item.second, &m, &e)) {
      ++s.dropped;
      log("dropped a message on " + item.first + ": " + e);
      continue;
    }
    ++s.messages;
    reporting.insert(m.camera);
    newest_t = std::max(newest_t, m.t);
    auto& slot = frames[m.frame];
    slot.first = m.t;
    slot.second.push_back(std::move(m));
    // Complete frames, older frames once a later one is complete, and frames that the silent
    // cameras have let wait for options.late_s, in order: hand-offs go on with the cameras
    // that report.
    while (!frames.empty()) {
      auto first = frames.begin();
      const bool complete = int(first->second.second.size()) >= options.cameras;
      const bool overtaken = frames.size() > 1 &&
                             int(std::prev(frames.end())->second.second.size()) >= options.cameras;
      const bool late = newest_t - first->second.first >= options.late_s;
      if (!complete && !overtaken && !late) break;
      if (!complete && !said_silent && int(reporting.size()) < options.cameras) {
        std::string names;
        for (const auto& c : reporting) names += (names.empty() ? "" : ", ") + c;
        log(std::to_string(options.cameras - int(reporting.size())) + " of " +
            std::to_string(options.cameras) + " cameras silent; handing off with " + names);
        said_silent = true;
      }
      decide(first->second.first, first->second.second);
      frames.erase(first);
    }
  }
  for (const auto& [frame, slot] : frames) decide(slot.first, slot.second);
  return s;
}

RobotProcessSummary RunRobotProcess(RobotRun& run, const SurveilScene& scene, Inbox& inbox,
                                    MqttLink& link, const Pacer& pacer, const ProcessLog& log) {
  RobotProcessSummary s;
  std::deque<HandOff> due;
  for (int f = 0; f < scene.frames; ++f) {
    const double t = f / scene.fps;
    if (!pacer.WaitFor(t)) break;  // stopped: the trial ends here, its files complete
    std::pair<std::string, std::string> item;
    while (inbox.Pop(&item, 0.0)) {
      HandOff h;
      std::string e;
      if (!HandOffFromJson(item.second, &h, &e)) {
        ++s.dropped;
        log("dropped a message on " + item.first + ": " + e);
        continue;
      }
      due.push_back(h);
    }
    // A hand-off from the robot's future (the camera's clock ahead of this one) waits until its
    // time: the robot acts on what the centre knew by now, as in one process.
    std::stable_sort(due.begin(), due.end(),
                     [](const HandOff& x, const HandOff& y) { return x.t < y.t; });
    while (!due.empty() && due.front().t <= t + 1e-6) {
      if (!run.Receive(due.front(), t)) {
        ++s.duplicates;
        char line[96];
        std::snprintf(line, sizeof(line), "hand-off t=%.1f s received again, ignored",
                      due.front().t);
        log(line);
      }
      due.pop_front();
    }
    const RobotStep step = run.Frame(t);
    if (f % 10 == 0) {
      char status[256];
      std::snprintf(status, sizeof(status),
                    "{\"version\": 1, \"t\": %.2f, \"phase\": \"%s\", \"x\": %.3f, \"y\": %.3f, "
                    "\"yaw\": %.3f}",
                    t, RobotPhaseName(step.phase), run.pose().position.x(), run.pose().position.y(),
                    run.pose().yaw);
      std::string e;
      link.Publish(MqttTopics::kRobotStatus, status, 0, &e);  // QoS 0: the next one will come
    }
  }
  return s;
}

namespace {

/// The corner camera's view of the simulated room, frame by frame at the pacer's time.
class SceneCameraImages final : public ImageSource {
 public:
  SceneCameraImages(const SurveilScene& scene, const Pacer& pacer, std::size_t frames)
      : scene_(scene), pacer_(pacer), frames_(frames) {}
  std::size_t size() const override { return frames_; }
  bool Read(std::size_t i, ImageFrame* frame, std::string* error) override {
    frame->stamp = double(i) / scene_.fps;
    frame->image = RenderFixedCamera(scene_, frame->stamp);
    if (pacer_.WaitFor(frame->stamp)) return true;
    *error = "stopped";
    return false;
  }

 private:
  const SurveilScene& scene_;
  const Pacer& pacer_;
  std::size_t frames_;
};

/// The camera station as an image plugin: its sightings (floor position and colour model) are
/// the frame's detections, and kept for the publisher.
class StationPlugin final : public ImagePlugin {
 public:
  explicit StationPlugin(CameraStation& station) : station_(station) {}
  std::string name() const override { return "fixedcam " + station_.name(); }
  const std::vector<CameraSighting>& sightings() const { return sightings_; }

 protected:
  bool DoProcess(const ImageFrame& frame, ImageResult* result, std::string* error) override {
    if (!station_.Process(frame.stamp, frame.image, &sightings_, error)) return false;
    for (const CameraSighting& s : sightings_) {
      ImageDetection d;
      d.box = s.box;
      d.map = s.xy;
      result->detections.push_back(d);
    }
    return true;
  }

 private:
  CameraStation& station_;
  std::vector<CameraSighting> sightings_;
};

/// Each frame's sightings on the detections topic (QoS 0), when there is a link.
class SightingsPublisher final : public ImageSink {
 public:
  SightingsPublisher(const StationPlugin& station, const std::string& camera, MqttLink* link,
                     FixedCamProcessSummary* summary)
      : station_(station), camera_(camera), link_(link), summary_(*summary) {}
  bool Add(std::size_t i, const ImageFrame& frame, const ImageResult&, double,
           std::string*) override {
    const std::vector<CameraSighting>& sightings = station_.sightings();
    summary_.sightings += int(sightings.size());
    if (link_) {
      SightingsMessage m{camera_, int(i), frame.stamp, sightings};
      std::string e;
      summary_.unsent += !link_->Publish(MqttTopics::kDetections, SightingsToJson(m), 0, &e);
    }
    return true;
  }

 private:
  const StationPlugin& station_;
  const std::string& camera_;
  MqttLink* link_;
  FixedCamProcessSummary& summary_;
};

}  // namespace

bool RunFixedCamProcess(const SurveilScene& scene, CameraStation& camera, MqttLink* link,
                        const Pacer& pacer, int frames, FixedCamProcessSummary* summary,
                        std::string* error) {
  const int n = frames ? std::min(frames, scene.frames) : scene.frames;
  summary->frames = n;
  SceneCameraImages images(scene, pacer, std::size_t(n));
  StationPlugin station(camera);
  SightingsPublisher publisher(station, camera.name(), link, summary);
  const ImageRunSummary run = RunImageBranch(images, station, {&publisher});
  if (run.ok()) return true;
  *error = "frame " + std::to_string(run.failed_at) + ": " + run.error;
  return false;
}

std::string SurveilTrialJson(const SurveilTrial& r) {
  // A number JSON can hold, else null (printf's "inf" / "nan" would make the file invalid).
  const auto num = [](double v, int digits) {
    if (!std::isfinite(v)) return std::string("null");
    char s[64];
    std::snprintf(s, sizeof(s), "%.*f", digits, v);
    return std::string(s);
  };
  char buf[768];
  std::snprintf(buf, sizeof(buf),
                "{\"version\": 1, \"seed\": %u, \"handoffs\": %d, \"handoff_error_m\": %s, "
                "\"mean_handoff_error_m\": %s, \"first_handoff_t\": %s, \"found_t\": %s, "
                "\"time_to_find_s\": %s, \"found_right\": %s, \"frames_after\": %d, "
                "\"in_view\": %s, \"on_target\": %s, \"hidden_frames\": %d, "
                "\"hidden_in_view\": %s}\n",
                r.seed, r.handoffs, num(r.handoff_error_m, 3).c_str(),
                num(r.mean_handoff_error_m, 3).c_str(), num(r.first_handoff_t, 2).c_str(),
                num(r.found_t, 2).c_str(), num(r.time_to_find_s, 2).c_str(),
                r.found_right ? "true" : "false", r.frames_after, num(r.in_view, 3).c_str(),
                num(r.on_target, 3).c_str(), r.hidden_frames, num(r.hidden_in_view, 3).c_str());
  return buf;
}

std::string SurveilTrialLine(const SurveilTrial& r) {
  char buf[512];
  std::snprintf(
      buf, sizeof(buf),
      "trial %2u: %2d hand-offs, localisation error %.2f m (mean %.2f), found %s at %.1f s, "
      "time to find %.1f s, in view %.0f %% / on target %.0f %% of %d frames after; hidden from "
      "the camera %d frames, in the robot's view in %.0f %% of them\n",
      r.seed, r.handoffs, r.handoff_error_m, r.mean_handoff_error_m,
      r.found_t < 0 ? "never" : (r.found_right ? "right" : "WRONG"), r.found_t, r.time_to_find_s,
      100 * r.in_view, 100 * r.on_target, r.frames_after, r.hidden_frames, 100 * r.hidden_in_view);
  return buf;
}

}  // namespace pptrack
