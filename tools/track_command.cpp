// `pptrack track` and `pptrack eval`.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "pipeline/mot_io.hpp"
#include "pipeline/output.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/simulator.hpp"
#include "pipeline/source.hpp"
#include "tools/cli_common.hpp"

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
  DetectorOptions detector;
};

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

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

int RunTrack(const TrackArgs& a) {
  TrackingConfig cfg;
  std::string error;
  if (!a.detector.ToConfig(&cfg.detection, &error)) {
    std::cerr << "pptrack track: " << error << "\n";
    return 2;
  }
  cfg.tracker.target_id = a.target;
  cfg.tracker.seed = a.seed;
  cfg.tracker.filter.particles = a.particles;
  auto tracking = PeopleTracking::Create(cfg, &error);
  if (!tracking) {
    std::cerr << "pptrack track: " << error << "\n";
    return 2;
  }
  auto source = OpenSource(a.input, cfg.detection.intrinsics, a.fps, &error);
  if (!source) {
    std::cerr << "pptrack track: " << error << "\n";
    return 1;
  }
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
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream jsonl(fs::path(a.out) / "tracks.jsonl"), mot(fs::path(a.out) / "tracks_mot.csv");
  if (ec || !jsonl || !mot) {
    std::cerr << "pptrack track: " << a.out << ": cannot write there\n";
    return 2;
  }
  std::ofstream gt;
  mot << "frame,id,x,y,is_target\n";
  std::vector<SimilaritySample> similarity;
  int frames = 0, failed = 0, target_frames = 0;
  for (int i = 0;; ++i) {
    Frame frame;
    const auto status = source->Next(&frame, &error);
    if (status == FrameSource::Status::kEnd) break;
    ++frames;
    if (status == FrameSource::Status::kError) {
      std::cerr << "pptrack track: error: " << error << "\n";
      jsonl << nlohmann::json{{"frame", i}, {"error", error}}.dump() << std::endl;
      ++failed;
      continue;
    }
    if (!poses.empty()) frame.T_world_camera = poses[std::size_t(frame.index)].second;
    const TrackingResult r = tracking->Process(frame);
    if (!r.detection.ok) ++failed;
    jsonl << FrameJson(frame.index, r).dump() << std::endl;  // a line at a time, flushed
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
    SimilaritySample s;
    s.t = frame.stamp_s;
    for (const auto& t : r.tracks.tracks)
      if (t.is_target && t.detection >= 0)
        s = {frame.stamp_s, t.joint, t.rho_motion, t.rho_color, t.rho_hog};
    similarity.push_back(s);  // zero while the target took no detection (lost, hidden)
    if (const auto* truth = source->truth()) {
      if (!gt.is_open()) {
        gt.open(fs::path(a.out) / "gt.csv");
        gt << GroundTruthCsvHeader() << "\n";
      }
      for (const auto& g : *truth) gt << GroundTruthCsvRow(g) << "\n";
    }
  }
  mot.flush();
  if (!WriteSimilarityPlot((fs::path(a.out) / "similarity.png").string(), similarity, &error)) {
    std::cerr << "pptrack track: " << error << "\n";
    ++failed;
  }
  if (a.target > 0 && !tracking->TrackExisted(a.target)) {
    std::cerr << "pptrack track: --target " << a.target << ": no track " << a.target
              << " was ever created\n";
    return 1;
  }
  std::cerr << "pptrack track: " << frames << " frames, " << failed << " failed, target tracked in "
            << target_frames << "; results in " << a.out
            << ": tracks.jsonl, tracks_mot.csv, similarity.png" << (gt.is_open() ? ", gt.csv" : "")
            << "\n";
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

}  // namespace

void AddTrackCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app->add_subcommand(
      "track", "Detect and track people in the world frame; one of them is the target");
  cmd->add_option("input", args->input, "PCD file, directory, or sim:SCENARIO?seed=N")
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
  args->detector.AddTo(cmd);
  cmd->footer(
      "Tracker: gamma 0.9, alpha 0.9, beta 0.7 (Eq. 20); gate chi2 9.21; confirmed after 3 hits in "
      "5 frames; lost after 0.5 s unseen; others deleted after 3 s, the target after 120 s; search "
      "alert after 8 s lost.");
  cmd->callback([args, exit_code] { *exit_code = RunTrack(*args); });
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

}  // namespace pptrack::cli
