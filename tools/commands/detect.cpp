// `pptrack detect` and `pptrack sample`.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "pipeline/io/pcd_source.hpp"
#include "pipeline/open_source.hpp"
#include "pipeline/people_detector.hpp"
#include "pipeline/report/output.hpp"
#include "pipeline/report/track_outputs.hpp"
#include "pipeline/run.hpp"
#include "pipeline/sim/synthetic_scene.hpp"
#include "pipeline/source.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct DetectArgs {
  std::string input = "sim:normal";
  int image_every = 30;
  std::string json_path;
  std::string image_path;
  double fps = 30.0;
  Settings settings;  // the detector's sections
};

int RunDetect(const DetectArgs& args) {
  TrackingConfig resolved;
  std::string error;
  if (!args.settings.Resolve(&resolved, &error)) {
    std::cerr << "pptrack detect: " << error << "\n";
    return 2;
  }
  const PipelineConfig& config = resolved.detection;
  if (!(args.fps > 0)) {
    std::cerr << "pptrack detect: --fps: must be > 0\n";
    return 2;
  }
  auto detector = PeopleDetector::Create(config, &error);
  if (!detector) {
    std::cerr << "pptrack detect: " << error << "\n";
    return 2;
  }
  if (args.image_every < 1) {
    std::cerr << "pptrack detect: --image-every: must be >= 1\n";
    return 2;
  }
  auto source = OpenSource(args.input, config.intrinsics, args.fps, &error);
  if (!source) {
    std::cerr << "pptrack detect: " << error << "\n";
    return 1;
  }
  for (const std::string& out : {args.json_path, args.image_path}) {
    if (!out.empty() && !NotAnInput(out, {args.input}, &error)) {
      std::cerr << "pptrack detect: " << error << "\n";
      return 2;
    }
  }
  auto json = DetectionJsonLinesSink(&std::cout, args.json_path, &error);
  if (!json) {
    std::cerr << "pptrack detect: " << error << "\n";
    return 1;
  }
  std::vector<DetectionSink*> sinks = {json.get()};
  std::unique_ptr<DetectionSink> images;
  if (!args.image_path.empty()) {
    images = AnnotatedImageSink(args.image_path, args.image_every, source->size().value_or(2) > 1);
    sinks.push_back(images.get());
  }
  const DetectionRunSummary s = RunDetection(
      *source, *detector, sinks,
      [](const std::string& line) { std::cerr << "pptrack detect: " << line << "\n"; });
  std::cerr << "pptrack detect: " << s.frames << " frame(s), " << s.failed << " failed, "
            << s.people << " people";
  std::string written;
  for (const DetectionSink* sink : sinks)
    if (const std::string w = sink->Written(); !w.empty())
      written += (written.empty() ? "" : ", ") + w;
  if (!written.empty()) std::cerr << "; results in " << written;
  if (!args.image_path.empty() && !images->Written().size())
    std::cerr << "; no image written (no frame was detected)";
  std::cerr << "\n";
  if (!s.write_errors.empty()) {
    std::cerr << "pptrack detect: could not write the results: " << s.write_errors.front()
              << "; the files hold the frames before it\n";
    return 1;
  }
  if (!s.gone.empty()) {
    std::cerr << "pptrack detect: the input is gone after " << s.frames
              << " frames; the results above are complete up to there\n";
    return 1;
  }
  return s.failed ? 1 : 0;
}

}  // namespace

void AddDetectCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app->add_subcommand(
      "detect", "Detect people in a PCD file, a directory of PCD files, or the built-in scene");
  cmd->add_option("input", args->input,
                  "PCD file, directory of PCD files (name order), TUM RGB-D sequence directory, "
                  "bag:FILE.bag[?topic=T] (a ROS 1 bag), openni2[:URI|FILE.oni] or "
                  "sim:SCENARIO; none: built-in synthetic scene");
  cmd->add_option("--json", args->json_path, "also write the JSON lines to this file");
  cmd->add_option("--image", args->image_path,
                  "write the RGB frame with boxes and confidences (OUT_NNNNNN.png per frame for "
                  "a directory)");
  cmd->add_option("--image-every", args->image_every,
                  "with several frames, write an image every K frames")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps, "stamps = index / fps for files without a grabber time")
      ->capture_default_str();
  AddSettings(cmd, &args->settings, DetectorSections());
  cmd->callback([args, exit_code] { *exit_code = RunDetect(*args); });
}

void AddSampleCommand(CLI::App* app, int* exit_code) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd =
      app->add_subcommand("sample", "Write the built-in synthetic scene as a binary PCD file");
  cmd->add_option("output", *out, "output .pcd path")->required();
  cmd->callback([out, exit_code] {
    const Frame f = SyntheticSceneFrame(CameraIntrinsics{});
    std::string error;
    if (!MakeParentDirectories(*out, &error) || !WritePcdFile(*out, *f.cloud, &error)) {
      std::cerr << "pptrack sample: " << error << "\n";
      *exit_code = 1;
      return;
    }
    std::cerr << "pptrack sample: wrote " << *out << " (" << f.cloud->width << "x"
              << f.cloud->height << " organized XYZRGBA)\n";
  });
}

}  // namespace pptrack::cli
