// `pptrack thermal synth | track | eval`: the thermal branch on image sequences
// (thermal-tracking.txt §3.3–§4.3).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "people/mean_shift.hpp"
#include "people/thermal_detect.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/plugins/thermal_plugin.hpp"
#include "pipeline/sim/pose_synth.hpp"
#include "pipeline/sim/thermal_synth.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct ThermalArgs {
  std::string seq, out = "out/thermal", init, range, condition;
  bool single_feature = false;
  MeanShiftConfig tracker;
  std::uint64_t seed = 1;
  int frames = 120;
  // thermal track: how the target is chosen
  std::string lock_on, pose, poses;
  // thermal detect
  std::string detector = "both", cascade;
  WarmRegionConfig warm;
};

struct Tracked {
  std::vector<MeanShiftResult> frames;  // frame 0: the initial box, distance 0
  double ms_per_frame = 0;
};

// The user's settings: the grey range and the first box (empty when not given). False + *error
// for a bad value (a usage error, exit 2).
bool ParseSettings(const ThermalArgs& a, GreyScaling* scaling, std::optional<ImageBox>* init,
                   std::string* error) {
  if (!a.range.empty()) {
    const auto r = ParseNumberList(a.range, 2);
    if (!r || !((*r)[1] > (*r)[0])) {
      *error = "--range takes low,high with high > low";
      return false;
    }
    scaling->low = (*r)[0], scaling->high = (*r)[1];
  }
  if (!a.init.empty()) {
    const auto v = ParseNumberList(a.init, 4);
    if (!v) {
      *error = "--init takes x,y,w,h";
      return false;
    }
    *init = ImageBox{(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
  }
  return a.tracker.IsValid(error);
}

// Runs one tracker per config over the sequence, reading each frame once.
bool TrackAll(ImageSequence* seq, const std::vector<MeanShiftConfig>& configs, const ImageBox& init,
              std::vector<Tracked>* out, std::string* error) {
  std::vector<MeanShiftTracker> trackers(configs.begin(), configs.end());
  out->assign(configs.size(), Tracked{});
  cv::Mat grey;
  if (!seq->Read(0, &grey, error)) return false;
  MeanShiftResult first;
  first.box = init, first.rho = 1, first.distance = 0;
  for (std::size_t k = 0; k < trackers.size(); ++k) {
    if (!trackers[k].Init(grey, init, error)) return false;
    (*out)[k].frames = {first};
  }
  for (std::size_t i = 1; i < seq->size(); ++i) {
    if (!seq->Read(i, &grey, error)) return false;
    for (std::size_t k = 0; k < trackers.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      (*out)[k].frames.push_back(trackers[k].Track(grey));
      (*out)[k].ms_per_frame += MsSince(t0) / double(seq->size() - 1);
    }
  }
  return true;
}

// Up to 8 frames evenly spread: the track's box in green (red once lost), the truth in white,
// while searching the people found in yellow with their pose's name.
bool WriteStrip(ImageSequence* seq, const std::vector<ImageResult>& results,
                const std::string& path, std::string* error) {
  const std::size_t n = std::min<std::size_t>(8, seq->size());
  std::vector<cv::Mat> tiles;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = n == 1 ? 0 : k * (seq->size() - 1) / (n - 1);
    cv::Mat grey, tile;
    if (!seq->Read(i, &grey, error)) return false;
    cv::cvtColor(grey, tile, cv::COLOR_GRAY2BGR);
    auto rect = [](const ImageBox& b) { return cv::Rect2f(b.x, b.y, b.width, b.height); };
    if (!seq->truth().empty()) cv::rectangle(tile, rect(seq->truth()[i]), {255, 255, 255}, 1);
    const ImageResult& r = results[i];
    for (const ImageDetection& d : r.detections) {
      cv::rectangle(tile, rect(d.box), {0, 230, 230}, 1);
      cv::putText(tile, d.label, {int(d.box.x), int(d.box.y) - 3}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                  {0, 230, 230}, 1);
    }
    char label[64];
    std::snprintf(label, sizeof(label), "#%zu %s", i + 1, r.state.c_str());
    for (const ImageTrack& t : r.tracks) {
      cv::rectangle(tile, rect(t.box), t.lost ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 220, 0), 2);
      std::snprintf(label, sizeof(label), "#%zu d=%.2f", i + 1, t.distance);
    }
    cv::putText(tile, label, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 220, 255}, 1);
    if (!tiles.empty() && tile.size() != tiles[0].size()) cv::resize(tile, tile, tiles[0].size());
    tiles.push_back(tile);
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  if (!cv::imwrite(path, strip)) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

int RunSynth(const ThermalArgs& a) {
  ThermalCondition c;
  const bool lock_on = a.condition == "lockon";
  if ((!lock_on && !ParseThermalCondition(a.condition, &c)) || a.frames < 2) {
    std::cerr << "pptrack thermal synth: the condition is s1, s2, s3 or lockon, --frames >= 2\n";
    return 2;
  }
  const ThermalSequence s =
      lock_on ? MakeLockOnSequence(a.seed, a.frames) : MakeThermalSequence(c, a.seed, a.frames);
  std::error_code ec;
  fs::create_directories(fs::path(a.out) / "img", ec);
  std::string error;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%08zu.png", i + 1);
    if (!cv::imwrite((fs::path(a.out) / "img" / name).string(), s.frames[i])) {
      std::cerr << "pptrack thermal synth: " << a.out << ": cannot write there\n";
      return 1;
    }
  }
  if (!WriteGroundTruthRects((fs::path(a.out) / "groundtruth_rect.txt").string(), s.truth,
                             &error)) {
    std::cerr << "pptrack thermal synth: " << error << "\n";
    return 1;
  }
  std::printf("thermal synth: %s, %zu frames of 320x240 in %s (img/, groundtruth_rect.txt)\n",
              s.name.c_str(), s.frames.size(), a.out.c_str());
  return 0;
}

// `thermal track`: the plugin's flow (Fig. 3) over the sequence: lock on (a given box, the
// first person found, or the person showing a pose), then mean-shift tracking.
int RunTrack(const ThermalArgs& a) {
  std::string error;
  GreyScaling scaling;
  std::optional<ImageBox> init;
  if (!ParseSettings(a, &scaling, &init, &error)) {
    std::cerr << "pptrack thermal track: " << error << "\n";
    return 2;
  }
  ThermalPluginConfig pc;
  pc.tracker = a.tracker;
  pc.tracker.edge_feature = !a.single_feature;
  PoseModel poses;
  if (a.lock_on == "pose") {
    pc.lock_on = LockOn::kPose;
    pc.pose = a.pose;
    if (a.poses.empty() || a.pose.empty() || init) {
      std::cerr << "pptrack thermal track: --lock-on pose needs --poses MODEL (thermal "
                   "train-poses) and --pose NAME, and no --init\n";
      return 2;
    }
    if (!poses.Load(a.poses, &error)) {
      std::cerr << "pptrack thermal track: " << error << "\n";
      return 1;
    }
    const auto& cl = poses.classes();
    if (std::none_of(cl.begin(), cl.end(), [&](const PoseClass& c) { return c.name == a.pose; })) {
      std::cerr << "pptrack thermal track: " << a.poses << " has no pose '" << a.pose << "'\n";
      return 2;
    }
  } else if (a.lock_on == "first") {
    if (init) {
      std::cerr << "pptrack thermal track: --lock-on first and --init exclude each other\n";
      return 2;
    }
    pc.lock_on = LockOn::kFirstDetection;
  } else if (!a.lock_on.empty()) {
    std::cerr << "pptrack thermal track: --lock-on is first or pose\n";
    return 2;
  }
  auto seq = ImageSequence::Open(a.seq, scaling, &error);
  if (!seq) {
    std::cerr << "pptrack thermal track: " << error << "\n";
    return 1;
  }
  if (a.lock_on.empty()) {
    if (!init && seq->truth().empty()) {
      std::cerr << "pptrack thermal track: " << a.seq
                << " has no groundtruth_rect.txt: give the target's first box with --init "
                   "x,y,w,h, or --lock-on first | pose\n";
      return 2;
    }
    pc.lock_on = LockOn::kGivenBox;
    pc.box = init ? *init : seq->truth()[0];
  }
  if (!pc.IsValid(&error)) {
    std::cerr << "pptrack thermal track: " << error << "\n";
    return 2;
  }
  ThermalPlugin plugin(pc, &poses);
  SequenceImages frames(*seq, false);
  ImageResults kept;
  const ImageRunSummary run = RunImageBranch(frames, plugin, {&kept});
  if (run.failure == ImageRunSummary::Failure::kRead) {
    std::cerr << "pptrack thermal track: " << run.error << " (frames before it are not written)\n";
    return 1;
  }
  if (!run.ok()) {
    std::cerr << "pptrack thermal track: frame " << run.failed_at + 1 << ": " << run.error << "\n";
    return 1;
  }
  const std::vector<ImageResult>& results = kept.results;
  const double ms = run.plugin_ms;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream csv(fs::path(a.out) / "boxes.csv");
  csv << "frame,x,y,w,h,distance,lost,state\n";
  int lost = 0, tracked = 0, first_lock = -1, hits = 0;
  double mae = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ImageResult& r = results[i];
    csv << i + 1 << ',';
    if (r.tracks.empty()) {
      csv << ",,,,,," << r.state << '\n';
      continue;
    }
    const ImageTrack& t = r.tracks[0];
    csv << t.box.x << ',' << t.box.y << ',' << t.box.width << ',' << t.box.height << ','
        << t.distance << ',' << int(t.lost) << ',' << r.state << '\n';
    lost += t.lost;
    ++tracked;
    if (first_lock < 0) first_lock = int(i);
    if (!seq->truth().empty()) {
      mae += BoxError(seq->truth()[i], t.box);
      hits += IntersectionOverUnion(seq->truth()[i], t.box) >= 0.5;
    }
  }
  if (!csv || !WriteStrip(seq.get(), results, (fs::path(a.out) / "strip.png").string(), &error)) {
    std::cerr << "pptrack thermal track: " << (error.empty() ? a.out + ": cannot write" : error)
              << "\n";
    return 1;
  }
  std::printf(
      "thermal track: %zu frames, %s tracker, locked on at frame %d (%d lock-ons), tracked in %d, "
      "lost in %d, %.3f ms per frame (one core); %s: boxes.csv (frame,x,y,w,h,d(y),lost,state), "
      "strip.png\n",
      results.size(), a.single_feature ? "single-feature" : "multi-feature", first_lock + 1,
      plugin.lock_count(), tracked, lost, ms / double(std::max<std::size_t>(1, results.size())),
      a.out.c_str());
  if (!seq->truth().empty() && tracked > 0)
    std::printf(
        "against the ground truth, over the tracked frames: MAE %.2f px (Eq. 31), IoU >= "
        "0.5 in %d of %d\n",
        mae / tracked, hits, tracked);
  return 0;
}

int RunEval(const ThermalArgs& a) {
  std::string error;
  GreyScaling scaling;
  std::optional<ImageBox> init;
  if (!ParseSettings(a, &scaling, &init, &error)) {
    std::cerr << "pptrack thermal eval: " << error << "\n";
    return 2;
  }
  auto seq = ImageSequence::Open(a.seq, scaling, &error);
  if (seq && seq->truth().empty()) error = a.seq + ": no groundtruth_rect.txt to evaluate against";
  MeanShiftConfig m = a.tracker, s = a.tracker;
  m.edge_feature = true, s.edge_feature = false;
  std::vector<Tracked> runs;
  if (!seq || seq->truth().empty() ||
      !TrackAll(seq.get(), {m, s}, seq->truth()[0], &runs, &error)) {
    std::cerr << "pptrack thermal eval: " << error << "\n";
    return 1;
  }
  const Tracked &multi = runs[0], &single = runs[1];
  std::printf("thermal eval: %s, %zu frames; error of Eq. (31) [px] against the ground truth\n",
              a.seq.c_str(), seq->size());
  std::printf("%7s %14s %15s\n", "frame", "multi-feature", "single-feature");
  double mae_m = 0, mae_s = 0;
  const std::size_t step = std::max<std::size_t>(1, seq->size() / 20);
  for (std::size_t i = 1; i < seq->size(); ++i) {
    const double em = BoxError(seq->truth()[i], multi.frames[i].box);
    const double es = BoxError(seq->truth()[i], single.frames[i].box);
    mae_m += em, mae_s += es;
    if (i % step == 0) std::printf("%7zu %14.2f %15.2f\n", i + 1, em, es);
  }
  const double n = double(std::max<std::size_t>(1, seq->size() - 1));
  std::printf("%7s %14.2f %15.2f   (mean absolute error; ms per frame %.3f / %.3f)\n", "MAE",
              mae_m / n, mae_s / n, multi.ms_per_frame, single.ms_per_frame);
  return 0;
}

// `thermal detect DIR`: both detectors of §3.1 on every frame of DIR (its `ir/` folder when it
// has one, the LLVIP layout), scored at IoU >= 0.5 against DIR/annotations/<frame>.xml (Pascal
// VOC) when that folder exists.
int RunDetect(const ThermalArgs& a) {
  std::string error;
  const bool use_warm = a.detector == "warm" || a.detector == "both";
  const bool use_cascade = a.detector == "cascade" || a.detector == "both";
  if (!use_warm && !use_cascade) {
    std::cerr << "pptrack thermal detect: --detector is warm, cascade or both\n";
    return 2;
  }
  if (!a.warm.IsValid(&error)) {
    std::cerr << "pptrack thermal detect: " << error << "\n";
    return 2;
  }
  std::unique_ptr<CascadePeopleDetector> cascade;
  if (use_cascade) {
    cascade = CascadePeopleDetector::Load(a.cascade.empty() ? DefaultFullBodyCascade() : a.cascade,
                                          &error);
    if (!cascade) {
      std::cerr << "pptrack thermal detect: " << error << "\n";
      return 1;
    }
  }
  const fs::path root(a.seq);
  const fs::path frames = fs::is_directory(root / "ir") ? root / "ir" : root;
  const fs::path notes = root / "annotations";
  const bool scored = fs::is_directory(notes);
  auto seq = ImageSequence::Open(frames.string(), GreyScaling{}, &error);
  if (!seq) {
    std::cerr << "pptrack thermal detect: " << error << "\n";
    return 1;
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream csv(fs::path(a.out) / "detections.csv");
  csv << "frame,detector,x,y,w,h\n";
  DetectionScore warm_score, cascade_score;
  double warm_ms = 0, cascade_ms = 0;
  int truths = 0;
  std::vector<cv::Mat> tiles;
  for (std::size_t i = 0; i < seq->size(); ++i) {
    cv::Mat grey;
    if (!seq->Read(i, &grey, &error)) {
      std::cerr << "pptrack thermal detect: " << error << "\n";
      return 1;
    }
    const std::string stem = fs::path(seq->file(i)).stem().string();
    std::vector<ImageBox> truth, warm, cas;
    if (scored && !ReadVocBoxes((notes / (stem + ".xml")).string(), "person", &truth, &error)) {
      std::cerr << "pptrack thermal detect: " << error << "\n";
      return 1;
    }
    truths += int(truth.size());
    if (use_warm) {
      const auto t0 = std::chrono::steady_clock::now();
      warm = DetectWarmRegions(grey, a.warm);
      warm_ms += MsSince(t0);
      warm_score += ScoreDetections(truth, warm);
    }
    if (use_cascade) {
      const auto t0 = std::chrono::steady_clock::now();
      cas = cascade->Detect(grey);
      cascade_ms += MsSince(t0);
      cascade_score += ScoreDetections(truth, cas);
    }
    for (const auto* set : {&warm, &cas})
      for (const ImageBox& b : *set)
        csv << stem << ',' << (set == &warm ? "warm" : "cascade") << ',' << b.x << ',' << b.y << ','
            << b.width << ',' << b.height << '\n';
    if (tiles.size() < 6) {  // the first frames: truth white, warm green, cascade orange
      cv::Mat tile;
      cv::cvtColor(grey, tile, cv::COLOR_GRAY2BGR);
      auto rect = [](const ImageBox& b) { return cv::Rect2f(b.x, b.y, b.width, b.height); };
      for (const ImageBox& b : truth) cv::rectangle(tile, rect(b), {255, 255, 255}, 2);
      for (const ImageBox& b : warm) cv::rectangle(tile, rect(b), {0, 220, 0}, 3);
      for (const ImageBox& b : cas) cv::rectangle(tile, rect(b), {0, 140, 255}, 3);
      cv::resize(tile, tile, cv::Size(480, tile.rows * 480 / std::max(1, tile.cols)));
      if (!tiles.empty() && tile.size() != tiles[0].size()) cv::resize(tile, tile, tiles[0].size());
      tiles.push_back(tile);
    }
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  if (!csv || !cv::imwrite((fs::path(a.out) / "strip.png").string(), strip)) {
    std::cerr << "pptrack thermal detect: " << a.out << ": cannot write\n";
    return 1;
  }
  const double n = double(seq->size());
  std::printf("thermal detect: %zu frames of %s%s\n", seq->size(), frames.string().c_str(),
              scored ? (", " + std::to_string(truths) + " people in the annotations").c_str()
                     : " (no annotations/: not scored)");
  std::printf("%-9s %9s %7s %5s %5s %5s %10s\n", "detector", "precision", "recall", "TP", "FP",
              "FN", "ms/frame");
  auto row = [&](const char* name, const DetectionScore& s, double ms) {
    if (scored)
      std::printf("%-9s %9.3f %7.3f %5d %5d %5d %10.1f\n", name, s.precision(), s.recall(),
                  s.true_positives, s.false_positives, s.false_negatives, ms / n);
    else
      std::printf("%-9s %9s %7s %5s %5d %5s %10.1f\n", name, "-", "-", "-", s.false_positives, "-",
                  ms / n);
  };
  if (use_warm) row("warm", warm_score, warm_ms);
  if (use_cascade) row("cascade", cascade_score, cascade_ms);
  std::printf("(IoU >= 0.5, one core); %s: detections.csv, strip.png\n", a.out.c_str());
  return 0;
}

}  // namespace

void AddThermalCommand(CLI::App* app, int* exit_code) {
  CLI::App* thermal = app->add_subcommand(
      "thermal", "The thermal branch: multi-feature mean-shift tracking on image sequences");
  thermal->require_subcommand(1);
  auto args = std::make_shared<ThermalArgs>();
  auto tracker_options = [args](CLI::App* cmd) {
    MeanShiftConfig& c = args->tracker;
    cmd->add_option("--grey-bits", c.grey_bits, "M: 2^M grey bins")->capture_default_str();
    cmd->add_option("--edge-threshold", c.edge_threshold, "Th on the Sobel magnitude")
        ->capture_default_str();
    cmd->add_option("--lost-distance", c.lost_distance, "d(y) above this: lost")
        ->capture_default_str();
    cmd->add_option("--range", args->range,
                    "16-bit frames: raw low,high mapped to 0-255 "
                    "(default: the first frame's min, max)");
  };
  CLI::App* synth =
      thermal->add_subcommand("synth", "Write a synthetic sequence (S1, S2, S3) with ground truth");
  synth
      ->add_option("condition", args->condition,
                   "s1, s2, s3 (Table 3's conditions) or lockon (three people, two poses)")
      ->required();
  synth->add_option("--out", args->out, "directory (img/, groundtruth_rect.txt)")->required();
  synth->add_option("--seed", args->seed)->capture_default_str();
  synth->add_option("--frames", args->frames)->capture_default_str();
  synth->callback([args, exit_code] { *exit_code = RunSynth(*args); });

  CLI::App* track = thermal->add_subcommand("track", "Track one person through a sequence");
  track->add_option("seq", args->seq, "directory of frames (or with img/ and ground truth)")
      ->required();
  track->add_option("--init", args->init,
                    "x,y,w,h of the target in the first frame "
                    "(default: the ground truth's first box)");
  track->add_flag("--single-feature", args->single_feature, "grey only (the traditional tracker)");
  track->add_option("--lock-on", args->lock_on,
                    "first: the first person found; pose: the one showing --pose (Fig. 3)");
  track->add_option("--poses", args->poses, "pose model of thermal train-poses (--lock-on pose)");
  track->add_option("--pose", args->pose, "the pose to lock on to, e.g. T (--lock-on pose)");
  track->add_option("--out", args->out, "output directory")->capture_default_str();
  tracker_options(track);
  track->callback([args, exit_code] { *exit_code = RunTrack(*args); });

  CLI::App* eval = thermal->add_subcommand(
      "eval", "Per-frame error (Eq. 31) and MAE of the multi- and single-feature trackers");
  eval->add_option("seq", args->seq, "directory with groundtruth_rect.txt")->required();
  tracker_options(eval);
  eval->callback([args, exit_code] { *exit_code = RunEval(*args); });

  CLI::App* detect = thermal->add_subcommand(
      "detect", "People in thermal frames: warm regions and a Haar cascade, P/R when annotated");
  detect->add_option("dir", args->seq, "frames (or ir/ + annotations/ of Pascal VOC boxes)")
      ->required();
  detect->add_option("--detector", args->detector, "warm, cascade or both")->capture_default_str();
  detect->add_option("--cascade", args->cascade,
                     "cascade XML (default: opencv-data's haarcascade_fullbody.xml)");
  detect->add_option("--sigmas", args->warm.sigmas, "warm above mean + this many std. dev.")
      ->capture_default_str();
  detect->add_option("--out", args->out, "output directory")->capture_default_str();
  detect->callback([args, exit_code] { *exit_code = RunDetect(*args); });
  AddThermalPoseCommands(thermal, exit_code);
}

}  // namespace pptrack::cli
