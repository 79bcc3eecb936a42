// `pptrack fixedcam SOURCE | fixedcam eval MOT_DIR`: the fixed-camera branch's detection
// (cooperative-surveillance.txt §2.1–§2.2) on videos and image sequences.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "people/thermal_detect.hpp"
#include "pipeline/bench/camera_speed.hpp"
#include "pipeline/files.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/plugins/fixed_camera.hpp"
#include "pipeline/report/image_outputs.hpp"
#include "pipeline/report/mot_io.hpp"
#include "tools/cli_common.hpp"
#include "tools/surveil_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct FixedCamArgs {
  std::string source, calib, camera, out = "out/fixedcam";
  int frames = 0;  // 0: all
  double hog_scale = 1.0, hog_upscale = 1.0;
  BlobConfig blobs;
  std::string mqtt;  // sim:surveil: publish the sightings on this broker
  double pace = 1.0, start_at = 0;
};

int RunFixedCam(const FixedCamArgs& a) {
  std::string error;
  if (!a.blobs.IsValid(&error) || a.frames < 0) {
    std::cerr << "pptrack fixedcam: " << (error.empty() ? "--frames >= 0" : error) << "\n";
    return 2;
  }
  cv::setNumThreads(1);  // the figure printed is one core's
  FixedCameraPlugin plugin(a.blobs, a.camera.empty() ? "camera" : a.camera);
  if (!a.calib.empty()) {
    std::vector<CameraCalibration> cams;
    if (!ReadCalibration(a.calib, &cams, &error)) {
      std::cerr << "pptrack fixedcam: " << error << "\n";
      return 1;
    }
    auto it = a.camera.empty() ? cams.begin()
                               : std::find_if(cams.begin(), cams.end(),
                                              [&](const auto& c) { return c.name == a.camera; });
    if (it == cams.end()) {
      std::cerr << "pptrack fixedcam: " << a.calib << " has no camera '" << a.camera << "'\n";
      return 2;
    }
    plugin.set_calibration(it->homography);
  }
  auto seq = ImageSequence::Open(a.source, GreyScaling{}, &error);
  if (!seq) {
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  const std::size_t n =
      a.frames ? std::min<std::size_t>(std::size_t(a.frames), seq->size()) : seq->size();
  std::string lock_error;
  const auto lock = OutputLock::Acquire(a.out, &lock_error);  // makes the folder; one run in it
  if (!lock) {
    std::cerr << "pptrack fixedcam: " << lock_error << "\n";
    return 1;
  }
  DetectionsCsvSink csv;
  if (!csv.Open((fs::path(a.out) / "blobs.csv").string(), &error)) {
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  DetectionStripSink strip(n);
  DetectionCountSink tally;
  SequenceImages frames(*seq, true);
  const ImageRunSummary run = RunImageBranch(frames, plugin, {&csv, &tally, &strip}, n);
  if (run.failure == ImageRunSummary::Failure::kRead) {
    std::cerr << "pptrack fixedcam: " << run.error << " (the frames before it are in blobs.csv)\n";
    return 1;
  }
  if (!run.ok()) {
    std::cerr << "pptrack fixedcam: frame " << run.failed_at + 1 << ": " << run.error << "\n";
    return 1;
  }
  if (!csv.Close(&error) || !strip.Write((fs::path(a.out) / "strip.png").string(), &error)) {
    std::cerr << "pptrack fixedcam: " << a.out << ": cannot write\n";
    return 1;
  }
  const DetectionCountSink::Stats st = tally.stats();
  std::printf(
      "fixedcam: %zu frames of %s; blobs per frame median %.0f (min %d, max %d), change from "
      "frame to frame mean %.2f (max %d); %.2f ms per frame median (%.0f frames/s, one core)%s\n"
      "%s: blobs.csv (frame,box,contact point,map position), strip.png\n",
      n, a.source.c_str(), st.median, st.min, st.max, st.mean_change, st.max_change, st.median_ms,
      1000.0 / std::max(1e-9, st.median_ms),
      a.calib.empty() ? "" : "; map positions from the calibration", a.out.c_str());
  return 0;
}

int RunFixedCamEval(const FixedCamArgs& a) {
  std::string error;
  FixedCamEvalResult r;
  cv::setNumThreads(1);  // ms per frame on one core, as every figure of pptrack's
  if (!EvaluateFixedCamDetectors(a.source, a.blobs, a.hog_scale, a.hog_upscale, &r, &error)) {
    std::cerr << "pptrack fixedcam eval: " << error << "\n";
    return 1;
  }
  const DetectionScore &sb = r.blobs, &sh = r.hog;
  const double blob_ms = r.blob_ms, hog_ms = r.hog_ms;
  const int people = r.people;
  const double n = double(r.frames);
  std::printf("fixedcam eval: %zu frames of %s, %d people (gt.txt, considered pedestrians)\n",
              r.frames, a.source.c_str(), people);
  std::printf("%-26s %9s %7s %5s %5s %5s %10s\n", "detector", "precision", "recall", "TP", "FP",
              "FN", "ms/frame");
  std::printf("%-26s %9.3f %7.3f %5d %5d %5d %10.1f\n", "MOG2 blobs", sb.precision(), sb.recall(),
              sb.true_positives, sb.false_positives, sb.false_negatives, blob_ms / n);
  std::printf("%-26s %9.3f %7.3f %5d %5d %5d %10.1f\n", "OpenCV HOG people detector",
              sh.precision(), sh.recall(), sh.true_positives, sh.false_positives,
              sh.false_negatives, hog_ms / n);
  for (const auto& [label, sc] : {std::pair{"  people 60-128 px tall", r.hog_small},
                                  std::pair{"  people >= 128 px tall", r.hog_tall}})
    std::printf("%-26s %9.3f %7.3f %5d %5d %5d\n", label, sc.precision(), sc.recall(),
                sc.true_positives, sc.false_positives, sc.false_negatives);
  std::printf(
      "(IoU >= 0.5, one to one; the background model starts at the first frame. HOG on the "
      "frame scaled by %.2f, its pyramid up to %.2fx: people from %.0f px tall; heights in the "
      "pixels of the scaled frame; one core)\n",
      a.hog_scale, a.hog_upscale,
      a.hog_scale * HogPeopleDetector(a.hog_scale, a.hog_upscale).MinPersonHeight());
  return 0;
}

}  // namespace

void AddFixedCamCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<FixedCamArgs>();
  CLI::App* cmd = app->add_subcommand(
      "fixedcam", "A fixed camera: background-subtraction blobs and their floor contact points");
  cmd->add_option("source", args->source, "video file, directory of frames, or sim:surveil?seed=N");
  cmd->add_option("--calib", args->calib, "calibration YAML (cameras: name, pairs: [u,v,x,y])");
  cmd->add_option("--camera", args->camera, "the calibration's camera (default: its first)");
  cmd->add_option("--frames", args->frames, "process at most this many frames (0: all)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_option("--mqtt", args->mqtt,
                  "sim:surveil only: publish each frame's sightings on this broker HOST[:PORT]");
  cmd->add_option("--pace", args->pace,
                  "sim:surveil only: simulated seconds per second (0: as fast as it can)")
      ->capture_default_str();
  cmd->add_option("--start-at", args->start_at,
                  "sim:surveil only: Unix time [s] at which the simulated clock is 0");
  cmd->add_option("--history", args->blobs.history, "MOG2 history [frames]")->capture_default_str();
  cmd->add_option("--var-threshold", args->blobs.var_threshold, "MOG2 variance threshold")
      ->capture_default_str();
  CLI::App* eval = cmd->add_subcommand(
      "eval", "Precision / recall of the blobs and of OpenCV's HOG against MOT ground truth");
  eval->add_option("mot_dir", args->source, "a MOT sequence (img1/, gt/gt.txt)")->required();
  eval->add_option("--hog-scale", args->hog_scale, "HOG on the frame scaled by this")
      ->check(CLI::Range(0.05, 4.0))
      ->capture_default_str();
  eval->add_option("--hog-upscale", args->hog_upscale,
                   "HOG's pyramid also enlarges the frame up to this: people down to 100/U px "
                   "tall (1: OpenCV's detectMultiScale, which only shrinks it)")
      ->check(CLI::Range(1.0, 4.0))
      ->capture_default_str();
  eval->callback([args, exit_code] { *exit_code = RunFixedCamEval(*args); });
  cmd->callback([cmd, args, exit_code] {
    if (!cmd->get_subcommands().empty()) return;  // `fixedcam eval` ran
    if (args->source.empty()) {
      std::cerr << "pptrack fixedcam: give a video file or a directory of frames\n";
      *exit_code = 2;
      return;
    }
    if (args->source.rfind("sim:", 0) == 0) {
      *exit_code =
          RunFixedCamSim(args->source, args->mqtt, args->pace, args->start_at, args->frames);
      return;
    }
    if (!args->mqtt.empty()) {
      std::cerr << "pptrack fixedcam: --mqtt is for sim:surveil (a video's blobs go to "
                   "blobs.csv)\n";
      *exit_code = 2;
      return;
    }
    *exit_code = RunFixedCam(*args);
  });
}

}  // namespace pptrack::cli
