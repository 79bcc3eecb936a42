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
#include "pipeline/plugins/fixed_camera.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/report/mot_io.hpp"
#include "tools/cli_common.hpp"
#include "tools/surveil_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct FixedCamArgs {
  std::string source, calib, camera, out = "out/fixedcam";
  int frames = 0;  // 0: all
  double hog_scale = 1.0;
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
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream csv(fs::path(a.out) / "blobs.csv");
  csv << "frame,x,y,w,h,contact_u,contact_v,map_x,map_y\n";
  std::vector<int> counts;
  std::vector<double> ms;
  std::vector<cv::Mat> tiles;
  const std::size_t every = std::max<std::size_t>(1, n / 8);
  for (std::size_t i = 0; i < n; ++i) {
    ImageFrame frame;
    frame.stamp = double(i);
    if (!seq->ReadColour(i, &frame.image, &error)) {
      std::cerr << "pptrack fixedcam: " << error << " (the frames before it are in blobs.csv)\n";
      return 1;
    }
    ImageResult r;
    const auto t0 = std::chrono::steady_clock::now();
    if (!plugin.Process(frame, &r, &error)) {
      std::cerr << "pptrack fixedcam: frame " << i + 1 << ": " << error << "\n";
      return 1;
    }
    ms.push_back(MsSince(t0));
    counts.push_back(int(r.detections.size()));
    for (const ImageDetection& d : r.detections) {
      csv << i + 1 << ',' << d.box.x << ',' << d.box.y << ',' << d.box.width << ',' << d.box.height
          << ',' << d.box.cx() << ',' << d.box.y + d.box.height << ',';
      if (d.map)
        csv << d.map->x() << ',' << d.map->y();
      else
        csv << ',';
      csv << '\n';
    }
    if (i % every == every / 2 && tiles.size() < 8) {  // blobs green, contact points red
      cv::Mat tile = frame.image.clone();
      for (const ImageDetection& d : r.detections) {
        cv::rectangle(tile, cv::Rect2f(d.box.x, d.box.y, d.box.width, d.box.height), {0, 220, 0},
                      2);
        const cv::Point2f foot(d.box.cx(), d.box.y + d.box.height);
        cv::circle(tile, foot, 4, {0, 0, 255}, cv::FILLED);
        if (d.map) {
          char label[32];
          std::snprintf(label, sizeof(label), "%.1f,%.1f", d.map->x(), d.map->y());
          cv::putText(tile, label, foot + cv::Point2f(5, 12), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                      {0, 0, 255}, 1);
        }
      }
      char label[48];
      std::snprintf(label, sizeof(label), "#%zu: %zu blobs", i + 1, r.detections.size());
      cv::putText(tile, label, {6, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 220, 255}, 2);
      cv::resize(tile, tile, cv::Size(384, tile.rows * 384 / std::max(1, tile.cols)));
      tiles.push_back(tile);
    }
  }
  cv::Mat strip;
  if (!tiles.empty()) cv::hconcat(tiles, strip);
  if (!csv || (!strip.empty() && !cv::imwrite((fs::path(a.out) / "strip.png").string(), strip))) {
    std::cerr << "pptrack fixedcam: " << a.out << ": cannot write\n";
    return 1;
  }
  // Stability: how much the blob count changes from one frame to the next.
  std::vector<double> sorted(counts.begin(), counts.end()), jumps;
  for (std::size_t i = 1; i < counts.size(); ++i)
    jumps.push_back(std::abs(counts[i] - counts[i - 1]));
  const int max_jump = jumps.empty() ? 0 : int(*std::max_element(jumps.begin(), jumps.end()));
  const double mean_jump = jumps.empty() ? 0 : [&] {
    double s = 0;
    for (double j : jumps) s += j;
    return s / double(jumps.size());
  }();
  std::printf(
      "fixedcam: %zu frames of %s; blobs per frame median %.0f (min %d, max %d), change from "
      "frame to frame mean %.2f (max %d); %.2f ms per frame median (%.0f frames/s, one core)%s\n"
      "%s: blobs.csv (frame,box,contact point,map position), strip.png\n",
      n, a.source.c_str(), Median(sorted), *std::min_element(counts.begin(), counts.end()),
      *std::max_element(counts.begin(), counts.end()), mean_jump, max_jump, Median(ms),
      1000.0 / std::max(1e-9, Median(ms)),
      a.calib.empty() ? "" : "; map positions from the calibration", a.out.c_str());
  return 0;
}

int RunFixedCamEval(const FixedCamArgs& a) {
  std::string error;
  std::map<int, std::vector<ImageBox>> truth;
  const fs::path root(a.source);
  if (!ReadMotChallengeBoxes((root / "gt" / "gt.txt").string(), &truth, &error)) {
    std::cerr << "pptrack fixedcam eval: " << error << "\n";
    return 1;
  }
  auto seq = ImageSequence::Open((root / "img1").string(), GreyScaling{}, &error);
  if (!seq) {
    std::cerr << "pptrack fixedcam eval: " << error << "\n";
    return 1;
  }
  BlobDetector blobs(a.blobs);
  HogPeopleDetector hog(a.hog_scale);
  DetectionScore sb, sh;
  double blob_ms = 0, hog_ms = 0;
  int people = 0;
  for (std::size_t i = 0; i < seq->size(); ++i) {
    cv::Mat bgr;
    if (!seq->ReadColour(i, &bgr, &error)) {
      std::cerr << "pptrack fixedcam eval: " << error << "\n";
      return 1;
    }
    const int frame = std::atoi(fs::path(seq->file(i)).stem().string().c_str());
    const std::vector<ImageBox>& t = truth[frame];
    people += int(t.size());
    auto t0 = std::chrono::steady_clock::now();
    sb += ScoreDetections(t, blobs.Apply(bgr));
    blob_ms += MsSince(t0);
    t0 = std::chrono::steady_clock::now();
    sh += ScoreDetections(t, hog.Detect(bgr));
    hog_ms += MsSince(t0);
  }
  const double n = double(seq->size());
  std::printf("fixedcam eval: %zu frames of %s, %d people (gt.txt, considered pedestrians)\n",
              seq->size(), a.source.c_str(), people);
  std::printf("%-26s %9s %7s %5s %5s %5s %10s\n", "detector", "precision", "recall", "TP", "FP",
              "FN", "ms/frame");
  std::printf("%-26s %9.3f %7.3f %5d %5d %5d %10.1f\n", "MOG2 blobs", sb.precision(), sb.recall(),
              sb.true_positives, sb.false_positives, sb.false_negatives, blob_ms / n);
  std::printf("%-26s %9.3f %7.3f %5d %5d %5d %10.1f\n", "OpenCV HOG people detector",
              sh.precision(), sh.recall(), sh.true_positives, sh.false_positives,
              sh.false_negatives, hog_ms / n);
  std::printf("(IoU >= 0.5, one to one; the background model starts at the first frame)\n");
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
