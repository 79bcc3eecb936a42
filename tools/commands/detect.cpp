// `pptrack detect` and `pptrack sample`.
#include <pcl/io/pcd_io.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "pipeline/open_source.hpp"
#include "pipeline/report/output.hpp"
#include "pipeline/people_detector.hpp"
#include "pipeline/source.hpp"
#include "pipeline/sim/synthetic_scene.hpp"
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
  DetectorOptions detector;
};

/// OUT.png for one frame; OUT_000007.png for frame 7 of several.
std::string ImagePathFor(const std::string& base, int index, bool several) {
  if (!several) return base;
  const fs::path p(base);
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%06d", index);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

Frame BuiltInFrame(const CameraIntrinsics& intrinsics) {
  SyntheticSceneConfig scene = DefaultSyntheticScene();
  scene.intrinsics = intrinsics;
  Frame f;
  f.cloud = pcl::make_shared<Cloud>(RenderSyntheticScene(scene));
  f.has_color = true;
  f.intrinsics = intrinsics;
  f.image = ImageFromCloud(*f.cloud, intrinsics);
  f.name = "<built-in synthetic scene>";
  return f;
}

int RunDetect(const DetectArgs& args) {
  PipelineConfig config;
  std::string error;
  if (!args.detector.ToConfig(&config, &error)) {
    std::cerr << "pptrack detect: " << error << "\n";
    return 2;
  }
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
  std::ofstream json_file;
  if (!args.json_path.empty()) {
    if (fs::path(args.json_path).has_parent_path())
      fs::create_directories(fs::path(args.json_path).parent_path());
    json_file.open(args.json_path);
    if (!json_file) {
      std::cerr << "pptrack detect: " << args.json_path << ": cannot write\n";
      return 2;
    }
  }
  auto emit = [&](const std::string& line) {
    std::cout << line << std::endl;  // a line at a time, flushed: a killed run keeps its frames
    if (json_file.is_open()) json_file << line << std::endl;
  };

  const bool several = source->size().value_or(2) > 1;
  int failed = 0, people = 0, frames = 0;
  bool warned_no_color = false;
  for (int i = 0;; ++i) {
    Frame frame;
    const std::string name = source->NextName();
    const FrameSource::Status status = source->Next(&frame, &error);
    if (status == FrameSource::Status::kEnd) break;
    ++frames;
    if (status == FrameSource::Status::kError) {
      std::cerr << "pptrack detect: error: " << error << "\n";
      emit(ErrorJson(i, name, error));
      ++failed;
      continue;
    }
    if (!frame.has_color && config.use_hog && !warned_no_color) {
      std::cerr << "pptrack detect: warning: " << frame.name
                << ": cloud has no colour; running without colour and HOG confirmation\n";
      warned_no_color = true;
    }
    const DetectionResult r = detector->Detect(frame);
    emit(DetectionJson(frame, r));
    if (!r.ok) {
      std::cerr << "pptrack detect: error: " << frame.name << ": " << r.error << "\n";
      ++failed;
      continue;
    }
    people += int(r.people.size());
    if (!args.image_path.empty() && frame.index % args.image_every == 0) {
      const std::string path = ImagePathFor(args.image_path, frame.index, several);
      if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
      if (!WriteAnnotatedImage(path, frame, r, &error)) {
        std::cerr << "pptrack detect: error: " << error << "\n";
        ++failed;
      }
    }
  }
  std::cerr << "pptrack detect: " << frames << " frame(s), " << failed << " failed, " << people
            << " people";
  if (!args.json_path.empty()) std::cerr << "; results in " << args.json_path;
  if (!args.image_path.empty()) std::cerr << "; image(s) at " << args.image_path;
  std::cerr << "\n";
  return failed ? 1 : 0;
}

}  // namespace

void AddDetectCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app->add_subcommand(
      "detect", "Detect people in a PCD file, a directory of PCD files, or the built-in scene");
  cmd->add_option("input", args->input,
                  "PCD file, directory of PCD files (name order), TUM RGB-D sequence directory, or "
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
  args->detector.AddTo(cmd);
  cmd->callback([args, exit_code] { *exit_code = RunDetect(*args); });
}

void AddSampleCommand(CLI::App* app, int* exit_code) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd =
      app->add_subcommand("sample", "Write the built-in synthetic scene as a binary PCD file");
  cmd->add_option("output", *out, "output .pcd path")->required();
  cmd->callback([out, exit_code] {
    const Frame f = BuiltInFrame(CameraIntrinsics{});
    if (fs::path(*out).has_parent_path()) fs::create_directories(fs::path(*out).parent_path());
    if (pcl::io::savePCDFileBinaryCompressed(*out, *f.cloud) != 0) {
      std::cerr << "pptrack sample: " << *out << ": cannot write\n";
      *exit_code = 1;
      return;
    }
    std::cerr << "pptrack sample: wrote " << *out << " (" << f.cloud->width << "x"
              << f.cloud->height << " organized XYZRGBA)\n";
  });
}

}  // namespace pptrack::cli
