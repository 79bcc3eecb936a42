// `pptrack track` and `pptrack eval`.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <thread>

#include "pipeline/mot_io.hpp"
#include "pipeline/thinned_series.hpp"
#include "pipeline/navigation.hpp"
#include "pipeline/output.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/simulator.hpp"
#include "pipeline/source.hpp"
#include "pipeline/viewer.hpp"
#include "tools/cli_common.hpp"
#include "tools/config_file.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct TrackArgs {
  std::string input = "sim:normal";
  std::string out = "out/track";
  std::string poses;
  int target = -1;
  std::uint32_t seed = 1;
  int particles = 100;
  double fps = 30.0;
  double stall_timeout_s = 10.0;  // 0: wait for ever
  TrackerConfig tracker;  // thresholds; target, seed and particles come from the fields above
  float body_offset_m = TrackingConfig{}.body_offset_m;
  DetectorOptions detector;
  std::string config_path;  // read before parsing (ExpandConfig); declared for --help
  std::string config_yaml;  // every option's value in use, written to the results
  bool map = false;         // map.bt, map.png, commands.jsonl
  bool drive = true;        // the simulator executes the commands
  bool realtime = false;    // play back at the recorded speed
  bool live = false;        // play a recording as a live sensor: newest frame wins
  bool progress = true;     // a progress line on a terminal
  std::string video;        // --video FILE
  int snapshots = 12;       // annotated frames kept in frames/ for `pptrack report`
  bool view = false;        // a live PCLVisualizer window
  std::string view_shot;    // the window's last view, saved at the end
  NavigationConfig navigation;
};

nlohmann::json CommandJson(const NavigationStep& s) {
  return {{"t", s.command.t},
          {"v", s.command.v},
          {"w", s.command.w},
          {"mode", ToString(s.command.mode)},
          {"reason", s.command.reason},
          {"robot", {s.robot.position.x(), s.robot.position.y(), s.robot.yaw}},
          {"plan_steps", s.plan.reachable ? s.plan.steps : -1},
          {"map_updated", s.map_updated},
          {"map_ms", s.map_ms},
          {"grid_ms", s.grid_ms}};
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

/// Wall time of one frame's stages [ms]: detection's own (StageTimes), the tracker's (what
/// PeopleTracking::Process spent beyond detection) and the map's (insertion + floor grid).
nlohmann::json TimesJson(const StageTimes& d, double process_ms, std::optional<double> map_ms) {
  nlohmann::json j = {{"voxel", d.voxel_ms},
                      {"ground", d.ground_ms},
                      {"cluster", d.cluster_ms},
                      {"subcluster", d.subcluster_ms},
                      {"hog", d.hog_ms},
                      {"detection", d.total_ms},
                      {"tracking", std::max(0.0, process_ms - d.total_ms)},
                      {"total", process_ms + map_ms.value_or(0.0)}};
  if (map_ms) j["map"] = *map_ms;  // a --map run
  return j;
}

nlohmann::json FrameJson(int index, const TrackingResult& r) {
  const TrackerFrame& f = r.tracks;
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& t : f.tracks) {
    std::vector<double> cov(t.covariance.data(), t.covariance.data() + 16);
    tracks.push_back({{"id", t.id},
                      {"state", ToString(t.state)},
                      {"is_target", t.is_target},
                      {"x", t.x[0]},
                      {"y", t.x[1]},
                      {"vx", t.x[2]},
                      {"vy", t.x[3]},
                      {"covariance", cov},
                      {"detection", t.detection},
                      {"rho_motion", Num(t.rho_motion)},
                      {"rho_color", Num(t.rho_color)},
                      {"rho_hog", Num(t.rho_hog)},
                      {"joint", Num(t.joint)}});
  }
  nlohmann::json search = nlohmann::json::array();
  for (const auto& p : f.search_points) search.push_back({p.x(), p.y()});
  nlohmann::json j = {{"frame", index},        {"t", f.t},
                      {"target", f.target_id}, {"target_lost", f.target_lost},
                      {"alert", f.alert},      {"search_points", search},
                      {"tracks", tracks},      {"detections", r.inputs.size()}};
  if (!r.detection.ok) j["error"] = r.detection.error;
  return j;
}

// SIGINT / SIGTERM end a run after the frame in hand; its summary files are still written.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void OnStopSignal(int sig) { g_stop_signal = sig; }

/// Installs the stop handlers for the lifetime of a run and restores the previous ones after.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    int_ = std::signal(SIGINT, OnStopSignal);
    term_ = std::signal(SIGTERM, OnStopSignal);
  }
  ~StopSignals() {
    std::signal(SIGINT, int_);
    std::signal(SIGTERM, term_);
  }

 private:
  void (*int_)(int) = SIG_DFL;
  void (*term_)(int) = SIG_DFL;
};

/// A handful of annotated frames spread evenly over a run of any length, for `pptrack report`:
/// every `every_`-th frame is kept in DIR/frames/; when more than `max` are kept, every second
/// one is deleted and the spacing doubles.
class Snapshots {
 public:
  Snapshots(const fs::path& dir, int max) : dir_(dir / "frames"), max_(max) {
    std::error_code ec;
    if (fs::is_directory(dir_, ec))  // a previous run's frames would mix with this run's
      for (const auto& e : fs::directory_iterator(dir_, ec))
        if (e.path().filename().string().rfind("frame_", 0) == 0) fs::remove(e.path(), ec);
    if (max_ > 0) fs::create_directories(dir_, ec);
  }
  bool Add(const Frame& frame, const TrackingResult& r, std::string* error) {
    if (max_ <= 0 || frame.index % every_ != 0) return true;
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.jpg", frame.index);
    if (!WriteTrackingImage((dir_ / name).string(), frame, r, error)) return false;
    kept_.push_back({frame.index, dir_ / name});
    if (int(kept_.size()) > max_) {
      every_ *= 2;
      std::vector<std::pair<int, fs::path>> left;
      std::error_code ec;
      for (auto& k : kept_)
        if (k.first % every_ == 0)
          left.push_back(k);
        else
          fs::remove(k.second, ec);
      kept_ = std::move(left);
    }
    return true;
  }

 private:
  fs::path dir_;
  int max_;
  int every_ = 15;
  std::vector<std::pair<int, fs::path>> kept_;
};

/// Called after each frame of a run, with its result (`bench soak` samples memory from it).
using FrameHook = std::function<void(const Frame&, const TrackingResult&, const FrameSource&)>;

int RunTrack(const TrackArgs& a, const FrameHook& hook = {}) {
  const StopSignals stop_signals;
  TrackingConfig cfg;
  std::string error;
  if (!a.detector.ToConfig(&cfg.detection, &error)) {
    std::cerr << "pptrack track: " << error << "\n";
    return 2;
  }
  cfg.tracker = a.tracker;
  cfg.body_offset_m = a.body_offset_m;
  cfg.tracker.target_id = a.target;
  cfg.tracker.seed = a.seed;
  cfg.tracker.filter.particles = a.particles;
  auto tracking = PeopleTracking::Create(cfg, &error);
  if (!tracking) {
    std::cerr << "pptrack track: " << error << "\n";
    return 2;
  }
  if (!(a.stall_timeout_s >= 0)) {
    std::cerr << "pptrack track: --stall-timeout must be >= 0 s (0: no timeout)\n";
    return 2;
  }
  auto source = OpenSource(a.input, cfg.detection.intrinsics, a.fps, &error);
  if (!source) {
    std::cerr << "pptrack track: " << error << "\n";
    return 1;
  }
  if (a.live && a.realtime) {
    std::cerr << "pptrack track: --live and --realtime exclude each other (--live already plays "
                 "at the recorded pace)\n";
    return 2;
  }
  if (a.live) source = AsLiveSensor(std::move(source));
  if (a.stall_timeout_s > 0) source = WithStallTimeout(std::move(source), a.stall_timeout_s);
  std::vector<std::pair<double, Eigen::Isometry3f>> poses;
  if (!a.poses.empty()) {
    if (!ReadTumPoses(a.poses, &poses, &error)) {
      std::cerr << "pptrack track: " << error << "\n";
      return 2;
    }
    for (std::size_t i = 1; i < poses.size(); ++i) {
      if (!(poses[i].first > poses[i - 1].first)) {
        std::cerr << "pptrack track: " << a.poses << ": timestamps are not increasing at entry "
                  << i + 1 << "\n";
        return 2;
      }
    }
    if (source->size() && poses.size() < *source->size()) {
      std::cerr << "pptrack track: " << a.poses << " has " << poses.size()
                << " poses, the input has " << *source->size() << " frames\n";
      return 2;
    }
  }
  std::unique_ptr<LiveViewer> viewer;
  if (a.view || !a.view_shot.empty()) {
    viewer = LiveViewer::Create(960, 720, &error);
    if (!viewer) {
      std::cerr << "pptrack track: " << error << "\n";
      return 2;
    }
  }
  bool window_closed = false;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream jsonl(fs::path(a.out) / "tracks.jsonl"), mot(fs::path(a.out) / "tracks_mot.csv");
  if (ec || !jsonl || !mot) {
    std::cerr << "pptrack track: " << a.out << ": cannot write there\n";
    return 2;
  }
  if (!WriteAtomically(  // the run can be repeated
          (fs::path(a.out) / "config.yaml").string(),
          [&](const std::string& tmp, std::string* e) {
            std::ofstream out(tmp);
            if (out << a.config_yaml && out.flush()) return true;
            *e = tmp + ": cannot write";
            return false;
          },
          &error)) {
    std::cerr << "pptrack track: " << error << "\n";
    return 2;
  }
  std::ofstream gt, commands;
  std::unique_ptr<Navigator> navigator;
  if (a.map) {
    navigator = Navigator::Create(a.navigation, &error);
    if (!navigator) {
      std::cerr << "pptrack track: " << error << "\n";
      return 2;
    }
    commands.open(fs::path(a.out) / "commands.jsonl");
    if (!commands) {
      std::cerr << "pptrack track: " << a.out << ": cannot write commands.jsonl there\n";
      return 2;
    }
  }
  std::unique_ptr<TrackVideo> video;
  if (!a.video.empty()) {
    video = TrackVideo::Create(a.video, a.fps, &error);
    if (!video) {
      std::cerr << "pptrack track: " << error << "\n";
      return 2;
    }
  }
  if (a.snapshots < 0) {
    std::cerr << "pptrack track: --snapshots must be >= 0\n";
    return 2;
  }
  Snapshots snapshots(a.out, a.snapshots);
  std::vector<Eigen::Vector2f> last_search;
  mot << "frame,id,x,y,is_target\n";
  ThinnedSeries<SimilaritySample> similarity;  // bounded over a run of any length
  int frames = 0, failed = 0, target_frames = 0;
  ThinnedSeries<double> latencies;  // live sources
  double max_latency = 0;
  std::string stalled;
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_progress = wall_start;
  std::optional<double> first_stamp;
  const bool show_progress = a.progress && isatty(fileno(stderr));  // quiet in logs
  for (int i = 0;; ++i) {
    if (g_stop_signal || window_closed) break;
    Frame frame;
    const auto status = source->Next(&frame, &error);
    if (status == FrameSource::Status::kFrame && a.realtime) {
      // At the recorded speed: frame k waits until its stamp's offset from the first has passed
      // (a slower pipeline just runs behind; recordings drop nothing).
      if (!first_stamp) first_stamp = frame.stamp_s;
      const double due = frame.stamp_s - *first_stamp;
      std::this_thread::sleep_until(
          wall_start +
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(due)));
    }
    if (show_progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(500)) {
        last_progress = now;
        const double s = std::chrono::duration<double>(now - wall_start).count();
        const double rate = s > 0 ? frames / s : 0;
        std::fprintf(stderr, "\rpptrack track: frame %d", frames);
        if (const auto n = source->size(); n && rate > 0)
          std::fprintf(stderr, " of %zu, %.1f frames/s, ETA %.0f s   ", *n, rate,
                       (double(*n) - frames) / rate);
        else
          std::fprintf(stderr, ", %.1f frames/s   ", rate);
        std::fflush(stderr);
      }
    }
    if (status == FrameSource::Status::kEnd) break;
    if (status == FrameSource::Status::kStalled) {  // the run ends; what it has is written
      stalled = error;
      std::cerr << "pptrack track: error: " << error << "\n";
      jsonl << nlohmann::json{{"frame", i}, {"error", error}}.dump() << std::endl;
      break;
    }
    ++frames;
    if (status == FrameSource::Status::kError) {
      std::cerr << "pptrack track: error: " << error << "\n";
      jsonl << nlohmann::json{{"frame", i}, {"error", error}}.dump() << std::endl;
      ++failed;
      continue;
    }
    if (!poses.empty()) frame.T_world_camera = poses[std::size_t(frame.index)].second;
    const auto t0 = std::chrono::steady_clock::now();
    const TrackingResult r = tracking->Process(frame);
    const double process_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!r.detection.ok) ++failed;
    std::optional<double> map_ms;
    if (navigator) {
      const NavigationStep step = navigator->Step(r);
      map_ms = step.map_ms + step.grid_ms;
      commands << CommandJson(step).dump() << std::endl;
      if (a.drive) source->Drive(step.command.v, step.command.w);
      if (!r.tracks.search_points.empty()) last_search = r.tracks.search_points;
    }
    nlohmann::json line = FrameJson(frame.index, r);
    line["ms"] = TimesJson(r.detection.times, process_ms, map_ms);
    if (frame.received) {  // a live source: sensor → result
      const double latency = std::chrono::duration<double, std::milli>(
                                 std::chrono::steady_clock::now() - *frame.received)
                                 .count();
      line["latency_ms"] = latency;
      line["dropped"] = source->dropped();
      latencies.Add(latency);
      max_latency = std::max(max_latency, latency);
    }
    jsonl << line.dump() << std::endl;  // a line at a time, flushed
    if (video && !video->Add(frame, r, &error)) {
      std::cerr << "pptrack track: " << error << "\n";
      video.reset();  // the run goes on without it
      ++failed;
    }
    if (!snapshots.Add(frame, r, &error)) {
      std::cerr << "pptrack track: " << error << "\n";
      ++failed;
    }
    if (viewer && !viewer->Show(frame, r)) window_closed = true;  // the run ends, written
    for (const auto& t : r.tracks.tracks) {
      if (t.state != TrackState::kConfirmed && t.state != TrackState::kOccluded) continue;
      char row[128];
      std::snprintf(row, sizeof(row), "%d,%d,%.4f,%.4f,%d\n", frame.index, t.id, t.x[0], t.x[1],
                    int(t.is_target));
      mot << row;
      if (t.is_target) {
        ++target_frames;
      }
    }
    mot.flush();  // a frame at a time: a killed run keeps every completed frame
    SimilaritySample s;
    s.t = frame.stamp_s;
    for (const auto& t : r.tracks.tracks)
      if (t.is_target && t.detection >= 0)
        s = {frame.stamp_s, t.joint, t.rho_motion, t.rho_color, t.rho_hog};
    similarity.Add(s);  // zero while the target took no detection (lost, hidden)
    if (const auto* truth = source->truth()) {
      if (!gt.is_open()) {
        gt.open(fs::path(a.out) / "gt.csv");
        gt << GroundTruthCsvHeader() << "\n";
      }
      for (const auto& g : *truth) gt << GroundTruthCsvRow(g) << "\n";
      gt.flush();
    }
    if (hook) hook(frame, r, *source);
  }
  mot.flush();
  if (show_progress) std::fprintf(stderr, "\n");
  if (!WriteAtomically((fs::path(a.out) / "similarity.png").string(),
                       [&](const std::string& tmp, std::string* e) {
                         return WriteSimilarityPlot(tmp, similarity.items(), e);
                       },
                       &error)) {
    std::cerr << "pptrack track: " << error << "\n";
    ++failed;
  }
  std::string outputs = "config.yaml, tracks.jsonl, tracks_mot.csv, similarity.png";
  if (a.snapshots > 0) outputs += ", frames/";
  if (video) {
    if (video->Close(&error)) {
      outputs += ", " + fs::path(a.video).filename().string() + " (" +
                 std::to_string(video->frames()) + " frames)";
    } else {
      std::cerr << "pptrack track: " << error << "\n";
      ++failed;
    }
  }
  if (navigator) {
    navigator->FinishMap();
    const fs::path bt = fs::path(a.out) / "map.bt", png = fs::path(a.out) / "map.png";
    if (!WriteAtomically(
            bt.string(),
            [&](const std::string& tmp, std::string* e) { return navigator->map().Save(tmp, e); },
            &error) ||
        !WriteAtomically(
            png.string(),
            [&](const std::string& tmp, std::string* e) {
              return WriteMapImage(tmp, navigator->Floor(), navigator->robot_path(),
                                   navigator->target_path(), navigator->plan(), last_search, 3, e);
            },
            &error)) {
      std::cerr << "pptrack track: " << error << "\n";
      ++failed;
    }
    outputs += ", commands.jsonl, map.bt, map.png";
  }
  if (viewer && !a.view_shot.empty()) {
    if (viewer->SaveScreenshot(a.view_shot, &error))
      outputs += ", " + a.view_shot;
    else {
      std::cerr << "pptrack track: " << error << "\n";
      ++failed;
    }
  }
  if (window_closed)
    std::cerr << "pptrack track: the viewer window was closed after " << frames
              << " frames; the results are complete up to there\n";
  if (a.target > 0 && !tracking->TrackExisted(a.target)) {
    std::cerr << "pptrack track: --target " << a.target << ": no track " << a.target
              << " was ever created\n";
    return 1;
  }
  std::cerr << "pptrack track: " << frames << " frames, " << failed << " failed, target tracked in "
            << target_frames << "; results in " << a.out << ": " << outputs
            << (gt.is_open() ? ", gt.csv" : "") << "\n";
  if (!latencies.empty()) {  // percentiles of an evenly spaced sample on long runs
    std::vector<double> l = latencies.items();
    std::sort(l.begin(), l.end());
    std::fprintf(
        stderr,
        "pptrack track: live input: %zu frame(s) dropped (the pipeline was slower than the "
        "sensor; the newest frame wins); latency sensor to result: median %.1f ms, 95th "
        "percentile %.1f ms, max %.1f ms\n",
        source->dropped(), l[l.size() / 2], l[std::min(l.size() - 1, l.size() * 95 / 100)],
        max_latency);
  }
  if (!stalled.empty()) {
    std::cerr << "pptrack track: the input stalled after " << frames
              << " frames; the results above are complete up to there\n";
    return 1;
  }
  if (g_stop_signal) {
    std::cerr << "pptrack track: stopped by " << (g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM")
              << " after " << frames << " frames; the results above are complete up to there\n";
    return 128 + g_stop_signal;
  }
  return failed ? 1 : 0;
}

struct EvalArgs {
  std::string gt, tracks;
  float threshold = 0.5f;
  float min_visible = 0.25f;
};

int RunEval(const EvalArgs& a) {
  std::vector<MotObject> gt, hyp;
  std::string error;
  if (!ReadGroundTruthCsv(a.gt, a.min_visible, &gt, &error) ||
      !ReadTracksCsv(a.tracks, &hyp, &error)) {
    std::cerr << "pptrack eval: " << error << "\n";
    return 2;
  }
  if (!(a.threshold > 0)) {
    std::cerr << "pptrack eval: --threshold must be > 0\n";
    return 2;
  }
  const MotMetrics m = EvaluateMot(gt, hyp, a.threshold);
  std::printf("%s\n", m.BriefReport().c_str());
  std::printf("  matched within %.2f m on the floor; ground truth at least %.0f %% visible\n",
              a.threshold, 100 * a.min_visible);
  return 0;
}

struct TrackerBenchArgs {
  int people = 10;
  int particles = 100;
  int frames = 10000;
};

double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096.0 / (1024.0 * 1024.0);
}

int RunTrackerBench(const TrackerBenchArgs& a) {
  if (a.people < 1 || a.particles < 2 || a.frames < 10) {
    std::cerr << "pptrack bench tracker: need --people >= 1, --particles >= 2, --frames >= 10\n";
    return 2;
  }
  TrackerConfig cfg;
  cfg.filter.particles = a.particles;
  Tracker tracker(cfg);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  // People walking in circles of their own, far enough apart to stay distinct.
  std::vector<TrackDetection> dets(a.people);
  for (int i = 0; i < a.people; ++i) {
    ColorHistogram h;
    h.bins[i % ColorHistogram::kBins] = 1;
    h.mass = 1;
    dets[i].color = h;
    dets[i].rho_hog = 0.7;
  }
  const Tracker::Probe no = [](const Eigen::Vector2f&) { return false; };
  const Tracker::Probe yes = [](const Eigen::Vector2f&) { return true; };
  std::vector<double> ms;
  double rss_at_1000 = 0;
  std::size_t live = 0;
  for (int k = 0; k < a.frames; ++k) {
    const double t = k / 30.0;
    for (int i = 0; i < a.people; ++i) {
      const float phase = float(t) * 0.3f + i;
      dets[i].position = {2.0f * i + std::cos(phase) + noise(rng), std::sin(phase) + noise(rng)};
    }
    const auto t0 = std::chrono::steady_clock::now();
    const TrackerFrame f = tracker.Update(t, dets, no, yes);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    live = f.tracks.size();
    if (k == 1000) rss_at_1000 = RssMb();
  }
  std::sort(ms.begin(), ms.end());
  std::printf("tracker update, %d people, %d particles each, %d frames (one core):\n", a.people,
              a.particles, a.frames);
  std::printf("  ms per update: median %.3f, 99th percentile %.3f\n", ms[ms.size() / 2],
              ms[ms.size() * 99 / 100]);
  std::printf("  live tracks at the end: %zu; RSS after 1000 frames %.1f MB, at the end %.1f MB\n",
              live, rss_at_1000, RssMb());
  return 0;
}

struct SoakArgs {
  int frames = 10000;
  int every = 500;
  std::uint32_t seed = 1;
  std::string out = "out/soak";
  bool map = true;
};

// `pptrack bench soak`: the whole `track` run (detection, tracking, map, every output file) on
// the simulator's `soak` scenario — six people walking in a room for as long as asked — with
// the process's resident memory and the live tracks sampled as it goes (issue 10).
int RunSoak(const SoakArgs& a) {
  if (a.frames < 100 || a.every < 1) {
    std::cerr << "pptrack bench soak: need --frames >= 100 and --every >= 1\n";
    return 2;
  }
  TrackArgs t;
  t.input = "sim:soak?frames=" + std::to_string(a.frames) + "&seed=" + std::to_string(a.seed);
  t.out = a.out;
  t.map = a.map;
  t.drive = false;  // the scenario's robot creeps forward by itself
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream csv(fs::path(a.out) / "soak.csv");
  if (ec || !csv) {
    std::cerr << "pptrack bench soak: " << a.out << ": cannot write there\n";
    return 2;
  }
  csv << "frame,t,rss_mb,live_tracks,confirmed_tracks,people_present,people_in_view,ms_per_frame\n";
  std::printf("soak: %d frames of sim:soak (seed %u), detection + tracking%s, one core\n", a.frames,
              a.seed, a.map ? " + map" : "");
  std::printf("%8s %8s %8s %6s %10s %8s %8s %9s\n", "frame", "t [s]", "RSS [MB]", "live",
              "confirmed", "present", "in view", "ms/frame");
  // Growth is judged from the end of the first minute (30 fps), or of the first third of a
  // shorter run, when start-up allocations are over.
  const int reference = std::min(30 * 60, a.frames / 3);
  double peak = 0, at_minute = 0, last_rss = 0, window_ms = 0, total_ms = 0;
  int max_live = 0, max_excess = -1000, window = 0, frames = 0, present_max = 0;
  auto last = std::chrono::steady_clock::now();
  const int code = RunTrack(t, [&](const Frame& f, const TrackingResult& r, const FrameSource& s) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    window_ms += ms;
    total_ms += ms;
    ++window;
    ++frames;
    int confirmed = 0, in_view = 0, present = 0;
    for (const TrackReport& tr : r.tracks.tracks)
      confirmed += tr.state == TrackState::kConfirmed || tr.state == TrackState::kOccluded;
    if (const auto* truth = s.truth()) {
      present = int(truth->size());
      for (const GroundTruth& g : *truth) in_view += g.visible_fraction >= 0.25f;
    }
    const int live = int(r.tracks.tracks.size());
    max_live = std::max(max_live, live);
    max_excess = std::max(max_excess, live - present);
    present_max = std::max(present_max, present);
    const double rss = RssMb();
    peak = std::max(peak, rss);
    if (f.index + 1 == reference) at_minute = rss;
    last_rss = rss;
    if ((f.index + 1) % a.every == 0 || f.index + 1 == a.frames) {
      std::printf("%8d %8.1f %8.1f %6d %10d %8d %8d %9.1f\n", f.index + 1, f.stamp_s, rss, live,
                  confirmed, present, in_view, window_ms / window);
      std::fflush(stdout);
      char row[160];
      std::snprintf(row, sizeof(row), "%d,%.3f,%.1f,%d,%d,%d,%d,%.2f\n", f.index + 1, f.stamp_s,
                    rss, live, confirmed, present, in_view, window_ms / window);
      csv << row << std::flush;
      window = 0;
      window_ms = 0;
    }
  });
  std::printf(
      "soak: %d frames, %.1f ms per frame; RSS peak %.1f MB, %.1f MB at frame %d, %.1f MB at "
      "the end (%+.1f MB since frame %d); live tracks at most "
      "%d with %d people present (at most %+d beyond them); samples in %s/soak.csv\n",
      frames, frames ? total_ms / frames : 0.0, peak, at_minute, reference, last_rss,
      last_rss - at_minute, reference, max_live, present_max, max_excess, a.out.c_str());
  return code;
}

}  // namespace

void AddSoakBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<SoakArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "soak", "A long track run on the simulator: resident memory and live tracks over time");
  cmd->add_option("--frames", args->frames, "frames (30 per second)")->capture_default_str();
  cmd->add_option("--every", args->every, "print a sample every K frames")->capture_default_str();
  cmd->add_option("--seed", args->seed, "scenario seed")->capture_default_str();
  cmd->add_option("--out", args->out, "the run's output directory (soak.csv too)")
      ->capture_default_str();
  cmd->add_flag("!--no-map", args->map, "without the OctoMap / navigation stage");
  cmd->callback([args, exit_code] { *exit_code = RunSoak(*args); });
}

void AddTrackerBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<TrackerBenchArgs>();
  CLI::App* cmd = bench->add_subcommand("tracker", "Tracker update time and memory");
  cmd->add_option("--people", args->people, "people in view")->capture_default_str();
  cmd->add_option("--particles", args->particles, "particles per person")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunTrackerBench(*args); });
}

void AddTrackCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app->add_subcommand(
      "track", "Detect and track people in the world frame; one of them is the target");
  // A flag given twice (by --config and on the command line) keeps the last: the command line.
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd->add_option("--config", args->config_path,
                  "YAML file of these options (option: value, names as the flags without --, "
                  "optionally in sections); flags override it; `pptrack config dump` prints one");
  cmd->add_option(
         "input", args->input,
         "PCD file, directory of PCD files, TUM RGB-D sequence directory, openni2[:URI|FILE.oni] "
         "(a live OpenNI2 device or recording), or sim:SCENARIO?seed=N")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_option(
      "--poses", args->poses,
      "T_world_camera per frame (TUM: t tx ty tz qx qy qz qw); default: the frame's own "
      "pose, else a floor frame fixed at the first frame");
  cmd->add_option("--target", args->target,
                  "track id of the target (default: the first confirmed)");
  cmd->add_option("--seed", args->seed, "particle filter seed")->capture_default_str();
  cmd->add_option("--particles", args->particles, "particles per person")->capture_default_str();
  cmd->add_option("--fps", args->fps, "stamps = index / fps for files without a grabber time")
      ->capture_default_str();
  cmd->add_option("--stall-timeout", args->stall_timeout_s,
                  "end the run when the input delivers no frame for this long [s]; 0: wait")
      ->capture_default_str();
  TrackerConfig& t = args->tracker;
  cmd->add_option("--gamma", t.gamma, "Eq. 20 weight of motion")->capture_default_str();
  cmd->add_option("--alpha", t.alpha, "Eq. 20 weight of colour")->capture_default_str();
  cmd->add_option("--beta", t.beta, "Eq. 20 weight of HOG")->capture_default_str();
  cmd->add_option("--gate", t.gate_chi2, "Mahalanobis gate (chi2, 2 dof)")->capture_default_str();
  cmd->add_option("--body-sigma", t.body_sigma_m, "sigma_b added to Eq. 7 [m]")
      ->capture_default_str();
  cmd->add_option("--body-offset", args->body_offset_m,
                  "a body's centre lies this far beyond its visible side, along the ray [m]")
      ->capture_default_str();
  cmd->add_option("--confirm-hits", t.confirm_hits, "tentative -> confirmed after this many hits")
      ->capture_default_str();
  cmd->add_option("--confirm-window", t.confirm_window, "... within this many frames")
      ->capture_default_str();
  cmd->add_option("--lost-after", t.lost_after_s, "unseen (not occluded) this long: lost [s]")
      ->capture_default_str();
  cmd->add_option("--delete-after", t.delete_after_s, "others unseen this long: deleted [s]")
      ->capture_default_str();
  cmd->add_option("--forget-target-after", t.target_forget_s,
                  "the target lost this long: deleted [s]")
      ->capture_default_str();
  cmd->add_option("--merge-distance", t.merge_distance_m,
                  "two live tracks this close with similar colour are one person [m]; 0: off")
      ->capture_default_str();
  cmd->add_option("--alert-after", t.search_alert_s,
                  "target lost this long: search failed, alert [s]")
      ->capture_default_str();
  NavigationConfig& n = args->navigation;
  cmd->add_flag("--map", args->map,
                "build the OctoMap and drive: also writes map.bt, map.png, commands.jsonl");
  cmd->add_option("--video", args->video,
                  "also write the RGB stream with boxes, ids, the target and its similarity "
                  "(.mp4 or .avi; frame rate --fps)");
  cmd->add_option("--snapshots", args->snapshots,
                  "annotated frames kept in OUT/frames/, spread over the run (pptrack report "
                  "shows them); 0: none")
      ->capture_default_str();
  cmd->add_flag("--realtime", args->realtime,
                "play the input back at its recorded speed (stamps), not as fast as possible");
  cmd->add_flag("--view", args->view,
                "a live 3-D window (PCLVisualizer): the cloud, each person's box and id, the "
                "tracks' paths; closing it ends the run with its results written");
  cmd->add_option("--view-shot", args->view_shot,
                  "save the window's last view as a PNG at the end (implies --view)");
  cmd->add_flag("--live", args->live,
                "play the input as a live sensor would deliver it: at its recorded pace, the "
                "newest frame winning when processing is slower (dropped frames and latency "
                "reported); openni2 inputs are always live");
  cmd->add_flag("!--no-progress", args->progress,
                "no progress line (shown only when stderr is a terminal)");
  cmd->add_flag("!--no-drive", args->drive,
                "with --map on sim: write the commands but keep the scripted robot path");
  cmd->add_option("--follow-distance", n.control.follow_distance_m, "kept from the target [m]")
      ->capture_default_str();
  cmd->add_option("--action-frames", n.control.action_frames,
                  "alpha: frames that must agree before a turn / move changes")
      ->capture_default_str();
  cmd->add_option("--map-every", n.map_every, "every n-th frame goes into the map")
      ->capture_default_str();
  cmd->add_option("--threads", n.threads,
                  "1: one core (the reference); 2+: the map is inserted on a thread of its own")
      ->capture_default_str();
  cmd->add_flag("!--map-at-once", n.map_spread,
                "insert a map frame whole, not spread over the frames until the next one");
  cmd->add_option("--map-resolution", n.map.resolution_m, "octree leaf [m]")->capture_default_str();
  cmd->add_option("--max-range", n.map.max_range_m, "rays beyond this mark nothing [m]")
      ->capture_default_str();
  cmd->add_option("--robot-radius", n.traversability.robot_radius_m, "obstacle inflation [m]")
      ->capture_default_str();
  cmd->add_option("--robot-height", n.map.robot_height_m, "obstacles below this height [m]")
      ->capture_default_str();
  cmd->add_flag("--unknown-free", n.traversability.unknown_traversable,
                "unknown cells are traversable");
  ParticleFilterConfig& pf = t.filter;
  cmd->add_option("--sigma-accel", pf.sigma_accel,
                  "Eqs. 3-4: sigma of the constant-velocity model's acceleration [m/s^2]")
      ->capture_default_str();
  cmd->add_option("--init-speed-sigma", pf.init_speed_sigma,
                  "spread of a new track's initial velocity [m/s]")
      ->capture_default_str();
  cmd->add_option("--model-rate", t.model_rate,
                  "colour model adaptation per confident match (0: fixed model)")
      ->capture_default_str();
  cmd->add_option("--model-min-rho", t.model_min_rho,
                  "adapt the colour model only when rho_color is at least this")
      ->capture_default_str();
  cmd->add_option("--recover-max-color-distance", t.recover_max_color_distance,
                  "a lost track takes back only a detection this similar in colour "
                  "(Bhattacharyya distance) ...")
      ->capture_default_str();
  cmd->add_option("--recover-min-rho-hog", t.recover_min_rho_hog,
                  "... that looks like a person at least this much (rho_HOG, Eq. 18)")
      ->capture_default_str();
  cmd->add_flag("!--no-appearance", t.use_appearance,
                "motion only (alpha = beta = 0), the paper's particle-filter "
                "baseline");
  ControlConfig& c = n.control;
  cmd->add_option("--v-max", c.v_max, "forward speed limit [m/s]")->capture_default_str();
  cmd->add_option("--w-max", c.w_max, "turn rate limit [rad/s]")->capture_default_str();
  cmd->add_option("--a-max", c.a_max, "linear acceleration limit [m/s^2]")->capture_default_str();
  cmd->add_option("--dw-max", c.dw_max, "angular acceleration limit [rad/s^2]")
      ->capture_default_str();
  cmd->add_option("--k-v", c.k_v, "proportional gain on the distance error [1/s]")
      ->capture_default_str();
  cmd->add_option("--k-w", c.k_w, "proportional gain on the bearing [1/s]")->capture_default_str();
  cmd->add_option("--turn-deadband", c.turn_deadband_rad,
                  "a bearing below this judges 'no turn' [rad]")
      ->capture_default_str();
  cmd->add_option("--move-deadband", c.move_deadband_m,
                  "a distance error below this judges 'no move' [m]")
      ->capture_default_str();
  cmd->add_option("--turn-in-place", c.turn_in_place_rad,
                  "a waypoint further off than this: turn before moving [rad]")
      ->capture_default_str();
  cmd->add_option("--lookahead", c.lookahead_m,
                  "driving a path: steer at the point this far along it [m]")
      ->capture_default_str();
  cmd->add_option("--goal-reached", c.goal_reached_m,
                  "a path's goal counts as reached this close [m]")
      ->capture_default_str();
  cmd->add_option("--clearance", n.traversability.clearance_m,
                  "paths keep this much clear of inflated obstacles [m]")
      ->capture_default_str();
  cmd->add_option("--floor-margin", n.map.floor_margin_m,
                  "obstacles start this far above the floor [m]")
      ->capture_default_str();
  cmd->add_option("--person-radius", n.map.person_radius_m,
                  "points this close to a tracked person stay out of the map [m]")
      ->capture_default_str();
  cmd->add_option("--replan-every", n.replan_every,
                  "search / go-to paths are planned again this often [frames]")
      ->capture_default_str();
  cmd->add_option("--search-view-distance", n.search_view_distance_m,
                  "a search point is looked at from this far, not driven to [m]")
      ->capture_default_str();
  args->detector.AddTo(cmd);
  // Sections of the config file (and of --help); the detector's own options group themselves.
  const std::vector<std::pair<const char*, std::vector<const char*>>> groups = {
      {kRunGroup,
       {"input", "out", "poses", "seed", "fps", "stall-timeout", "realtime", "live", "threads"}},
      {kOutputGroup, {"video", "snapshots", "view", "view-shot", "no-progress"}},
      {kTrackerGroup,
       {"target",
        "particles",
        "sigma-accel",
        "init-speed-sigma",
        "gamma",
        "alpha",
        "beta",
        "gate",
        "body-sigma",
        "body-offset",
        "confirm-hits",
        "confirm-window",
        "lost-after",
        "delete-after",
        "forget-target-after",
        "merge-distance",
        "alert-after",
        "model-rate",
        "model-min-rho",
        "recover-max-color-distance",
        "recover-min-rho-hog",
        "no-appearance"}},
      {kMapGroup,
       {"map", "no-drive", "map-every", "map-at-once", "map-resolution", "max-range",
        "robot-radius", "robot-height", "unknown-free", "clearance", "floor-margin",
        "person-radius", "replan-every", "search-view-distance"}},
      {kControlGroup,
       {"follow-distance", "action-frames", "v-max", "w-max", "a-max", "dw-max", "k-v", "k-w",
        "turn-deadband", "move-deadband", "turn-in-place", "lookahead", "goal-reached"}},
  };
  for (const auto& [group, names] : groups)
    for (const char* name : names)
      if (CLI::Option* o = cmd->get_option_no_throw(
              std::string(name == std::string("input") ? "" : "--") + name))
        o->group(group);
  cmd->callback([args, exit_code, cmd] {
    args->config_yaml = "# input: " + args->input +
                        "  (repeat the run: pptrack track INPUT --config config.yaml)\n" +
                        ConfigYaml(*cmd, false);
    *exit_code = RunTrack(*args);
  });
}

void AddEvalCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app->add_subcommand("eval", "CLEAR MOT and IDF1 of tracks against ground truth");
  cmd->add_option("--gt", args->gt, "gt.csv (pptrack simulate / track on sim:)")->required();
  cmd->add_option("--tracks", args->tracks, "tracks_mot.csv (pptrack track)")->required();
  cmd->add_option("--threshold", args->threshold, "match distance on the floor [m]")
      ->capture_default_str();
  cmd->add_option("--min-visible", args->min_visible,
                  "ground truth counts when at least this fraction is visible")
      ->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunEval(*args); });
}

void AddConfigCommand(CLI::App* app, int* exit_code) {
  CLI::App* config = app->add_subcommand("config", "Configuration files");
  config->require_subcommand(1);
  CLI::App* dump = config->add_subcommand(
      "dump", "Print a YAML file of every `pptrack track` option with its default and meaning");
  dump->callback([app, exit_code] {
    std::cout << ConfigYaml(*app->get_subcommand("track"), true);
    *exit_code = 0;
  });
}

}  // namespace pptrack::cli
