// `pptrack simulate` and `pptrack bench render`.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "pipeline/bench/render_bench.hpp"
#if PPTRACK_HAVE_ROS
#include "pipeline/io/ros/bag_source.hpp"
#endif
#include "pipeline/report/recording.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/stop.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct SimulateArgs {
  std::string scenario;
  std::uint32_t seed = 1;
  int frames = 0;
  std::string real;
  std::string out;
  std::string bag;  // a frame format (ParseBagFrameFormat): DIR/frames.bag instead of PCDs
};

std::string ScenarioList() {
  std::string s;
  for (const auto& n : ScenarioNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int RunSimulate(const SimulateArgs& a) {
  std::string error;
  SimOptions options;
  options.seed = a.seed;
  options.frames = a.frames;
  options.real_people = a.real;
  auto sim = Simulator::Create(a.scenario, options, &error);
  if (!sim) {
    std::cerr << "pptrack simulate: " << error << "\n";
    return 2;
  }
  SimulatorSource source(std::move(sim));
  RecordingSummary r;
  std::string frames = "frame_NNNNNN.pcd";
  if (a.bag.empty()) {
    r = WriteRecording(source, a.out, ScenarioJson(source.simulator().scenario()));
  } else {
#if PPTRACK_HAVE_ROS
    BagFrameFormat format;
    if (!ParseBagFrameFormat(a.bag, &format, &error)) {
      std::cerr << "pptrack simulate: --bag " << error << "\n";
      return 2;
    }
    std::error_code ec;
    fs::create_directories(a.out, ec);
    const std::string path = (fs::path(a.out) / "frames.bag").string();
    auto writer = FrameBagWriter::Open(path, format, &error);
    if (!writer) {
      std::cerr << "pptrack simulate: " << error << "\n";
      return 1;
    }
    r = WriteRecording(source, a.out, ScenarioJson(source.simulator().scenario()),
                       [&writer](const Frame& f, std::string* e) { return writer->Write(f, e); });
    if (!writer->Close(&error) && r.error.empty()) r.error = error;
    frames = "frames.bag (" + a.bag + ")";
#else
    std::cerr << "pptrack simulate: --bag: this pptrack was built without ROS (scripts/setup "
                 "installs Debian's ROS packages; then rebuild)\n";
    return 2;
#endif
  }
  if (!r.ok()) {
    std::cerr << "pptrack simulate: " << r.error << "\n";
    return r.opened ? 1 : 2;
  }
  std::cerr << "pptrack simulate: " << r.frames << " frames of '" << a.scenario << "' (seed "
            << a.seed << ") in " << a.out << ": " << frames << ", poses.txt, gt.csv, scene.json\n";
  if (r.stopped) {
    std::cerr << "pptrack simulate: stopped by " << StopSignalName(StopSignal())
              << "; the frames above are complete\n";
    return 128 + StopSignal();
  }
  return 0;
}

struct RenderBenchArgs {
  std::string scenario = "crowd";
  int frames = 30;
  std::string real;
};

int RunRenderBench(const RenderBenchArgs& a) {
  std::string error;
  RenderFigures f;
  if (!MeasureRendering(a.scenario, a.frames, a.real, &f, &error)) {
    std::cerr << "pptrack bench render: " << error << "\n";
    return 2;
  }
  std::printf("render '%s' %s: %zu frames 640x480, %zu people in the scene, median %.1f in view\n",
              a.scenario.c_str(), a.real.empty() ? "(procedural people)" : "(real people)",
              f.frames, f.people, f.median_in_view);
  std::printf("  ms per frame (render + colour image, one core): median %.2f, min %.2f, max %.2f\n",
              f.median_ms, f.min_ms, f.max_ms);
  return 0;
}

}  // namespace

void AddSimulateCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app->add_subcommand(
      "simulate", "Render a scenario's RGB-D frames seen from a moving robot, with ground truth");
  cmd->add_option("scenario", args->scenario, "one of: " + ScenarioList())->required();
  cmd->add_option("--seed", args->seed, "same seed, same frames")->capture_default_str();
  cmd->add_option("--frames", args->frames, "number of frames (0: the scenario's length)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--real", args->real,
                  "five_people.pcd: draw its real people instead of procedural ones");
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_option("--bag", args->bag,
                  "frames into OUT/frames.bag (ROS 1) instead of PCD files: cloud (PointCloud2), "
                  "depth (16UC1 mm + camera_info + rgb8) or depth32 (32FC1 m); then ,lz4 (the "
                  "default) / ,bz2 / ,none; ,bgr for bgr8 colour");
  cmd->callback([args, exit_code] { *exit_code = RunSimulate(*args); });
}

void AddRenderBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<RenderBenchArgs>();
  CLI::App* cmd = bench->add_subcommand("render", "Simulator rendering time per frame");
  cmd->add_option("--scenario", args->scenario, "one of: " + ScenarioList())->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames to render")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--real", args->real, "five_people.pcd: real people instead of procedural");
  cmd->callback([args, exit_code] { *exit_code = RunRenderBench(*args); });
}

}  // namespace pptrack::cli
