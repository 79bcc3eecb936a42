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
#include "pipeline/bench/thermal_eval.hpp"
#include "pipeline/files.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/plugins/thermal_plugin.hpp"
#include "pipeline/report/image_outputs.hpp"
#include "pipeline/sim/pose_synth.hpp"
#include "pipeline/sim/thermal_synth.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct ThermalArgs {
  std::string seq, out = "out/thermal", init, range, condition;
  bool single_feature = false, thesis = false;
  MeanShiftConfig tracker;
  std::uint64_t seed = 1;
  int frames = 120;
  // thermal track: how the target is chosen
  std::string lock_on, pose, poses;
  // thermal detect
  std::string detector = "both", cascade;
  WarmRegionConfig warm;
};

MeanShiftConfig TrackerConfig(const ThermalArgs& a) {
  return a.thesis ? a.tracker.WithThesisModel() : a.tracker;
}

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
  return TrackerConfig(a).IsValid(error);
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
  std::string error;
  if (!WriteImageSequence(a.out, s.frames, s.truth, &error)) {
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
  pc.tracker = TrackerConfig(a);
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
    if (!init && seq->truth()[0].empty()) {
      std::cerr << "pptrack thermal track: " << a.seq
                << ": the target is not visible in the first frame (a NaN row of "
                   "groundtruth_rect.txt): give its box with --init x,y,w,h\n";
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
  TrackStripSink strip(seq->size(), seq->truth());
  const ImageRunSummary run = RunImageBranch(frames, plugin, {&kept, &strip});
  if (run.failure == ImageRunSummary::Failure::kRead) {
    std::cerr << "pptrack thermal track: " << run.error << " (frames before it are not written)\n";
    return 1;
  }
  if (!run.ok()) {
    std::cerr << "pptrack thermal track: frame " << run.failed_at + 1 << ": " << run.error << "\n";
    return 1;
  }
  const std::vector<ImageResult>& results = kept.results;
  std::string lock_error;
  const auto lock = OutputLock::Acquire(a.out, &lock_error);  // makes the folder; one run in it
  if (!lock) {
    std::cerr << "pptrack thermal track: " << lock_error << "\n";
    return 1;
  }
  TrackBoxStats st;
  if (!WriteTrackBoxes((fs::path(a.out) / "boxes.csv").string(), results, seq->truth(), &st,
                       &error) ||
      !strip.Write((fs::path(a.out) / "strip.png").string(), &error)) {
    std::cerr << "pptrack thermal track: " << error << "\n";
    return 1;
  }
  std::printf(
      "thermal track: %zu frames, %s tracker, locked on at frame %d (%d lock-ons), tracked in %d, "
      "lost in %d, %.3f ms per frame (one core); %s: boxes.csv (frame,x,y,w,h,d(y),lost,state), "
      "strip.png\n",
      results.size(), a.single_feature ? "single-feature" : "multi-feature", st.first_lock + 1,
      plugin.lock_count(), st.tracked, st.lost,
      run.plugin_ms / double(std::max<std::size_t>(1, results.size())), a.out.c_str());
  if (!seq->truth().empty() && st.tracked > 0)
    std::printf(
        "against the ground truth, over the tracked frames: MAE %.2f px (Eq. 31), IoU >= "
        "0.5 in %d of %d\n",
        st.mae_px, st.iou_hits, st.tracked);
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
  if (seq && seq->truth().empty())
    error = a.seq + ": no groundtruth_rect.txt (OTB) or groundtruth.txt (VOT) to evaluate against";
  if (seq && !seq->truth().empty() && seq->truth()[0].empty())
    error = a.seq + ": the target is not visible in the first frame (a NaN row), where the " +
            "trackers start from its box";
  MeanShiftConfig m = TrackerConfig(a), s = m;
  m.edge_feature = true, s.edge_feature = false;
  std::vector<TrackerRun> runs;
  if (!seq || seq->truth().empty() || seq->truth()[0].empty() ||
      !TrackWithEach(*seq, {m, s}, seq->truth()[0], &runs, &error)) {
    std::cerr << "pptrack thermal eval: " << error << "\n";
    return 1;
  }
  const TrackerRun &multi = runs[0], &single = runs[1];
  std::printf("thermal eval: %s, %zu frames; error of Eq. (31) [px] against the ground truth\n",
              a.seq.c_str(), seq->size());
  std::printf("%7s %14s %15s\n", "frame", "multi-feature", "single-feature");
  double mae_m = 0, mae_s = 0;
  const std::vector<double> em = TrackErrors(seq->truth(), multi, &mae_m);
  const std::vector<double> es = TrackErrors(seq->truth(), single, &mae_s);
  const std::size_t step = std::max<std::size_t>(1, seq->size() / 20);
  for (std::size_t k = 0; k < em.size(); ++k)
    if ((k + 1) % step == 0) std::printf("%7zu %14.2f %15.2f\n", k + 2, em[k], es[k]);
  std::printf("%7s %14.2f %15.2f   (mean absolute error; ms per frame %.3f / %.3f)\n", "MAE", mae_m,
              mae_s, multi.ms_per_frame, single.ms_per_frame);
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
  // A tracking sequence's ground truth (OTB / VOT) marks one target a frame, not everyone.
  const bool target_only = !scored && !seq->truth().empty();
  std::string lock_error;
  const auto lock = OutputLock::Acquire(a.out, &lock_error);  // makes the folder; one run in it
  if (!lock) {
    std::cerr << "pptrack thermal detect: " << lock_error << "\n";
    return 1;
  }
  ThermalDetectOptions options;
  options.warm = use_warm;
  options.warm_config = a.warm;
  options.cascade = cascade.get();
  if (scored) options.annotations_dir = notes.string();
  options.target_only = target_only;
  ThermalDetectResult d;
  if (!RunThermalDetectors(*seq, options, (fs::path(a.out) / "detections.csv").string(),
                           (fs::path(a.out) / "strip.png").string(), &d, &error)) {
    std::cerr << "pptrack thermal detect: " << error << "\n";
    return 1;
  }
  const int truths = d.truths;
  const double n = double(seq->size());
  std::printf("thermal detect: %zu frames of %s%s\n", seq->size(), frames.string().c_str(),
              scored        ? (", " + std::to_string(truths) + " people in the annotations").c_str()
              : target_only ? (", the target in " + std::to_string(truths) +
                               " frames of its ground truth (other people are not annotated: "
                               "recall only)")
                                  .c_str()
                            : " (no annotations/: not scored)");
  std::printf("%-9s %9s %7s %5s %5s %5s %10s\n", "detector", "precision", "recall", "TP", "FP",
              "FN", "ms/frame");
  auto row = [&](const char* name, const DetectionScore& s, double ms) {
    if (scored)
      std::printf("%-9s %9.3f %7.3f %5d %5d %5d %10.1f\n", name, s.precision(), s.recall(),
                  s.true_positives, s.false_positives, s.false_negatives, ms / n);
    else if (target_only)
      std::printf("%-9s %9s %7.3f %5d %5s %5d %10.1f\n", name, "-", s.recall(), s.true_positives,
                  "-", s.false_negatives, ms / n);
    else
      std::printf("%-9s %9s %7s %5s %5d %5s %10.1f\n", name, "-", "-", "-", s.false_positives, "-",
                  ms / n);
  };
  if (use_warm) row("warm", d.warm, d.warm_ms);
  if (use_cascade) row("cascade", d.cascade, d.cascade_ms);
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
    cmd->add_option("--parts", c.parts, "horizontal bands of the target, each with a histogram")
        ->capture_default_str();
    cmd->add_flag("--thesis", args->thesis,
                  "the thesis's tracker: one histogram (--parts 1), one start, every pixel");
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
