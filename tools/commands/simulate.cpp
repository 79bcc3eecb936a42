// `pptrack simulate` and `pptrack bench render`.
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "pipeline/report/mot_io.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/io/tum_source.hpp"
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
};

std::string ScenarioList() {
  std::string s;
  for (const auto& n : ScenarioNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

nlohmann::json SceneJson(const Scenario& s) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const auto& b : s.boxes)
    boxes.push_back({{"min", {b.min.x(), b.min.y(), b.min.z()}},
                     {"max", {b.max.x(), b.max.y(), b.max.z()}},
                     {"color", {b.color[0], b.color[1], b.color[2]}}});
  const auto& k = s.sensor.intrinsics;
  return {{"scenario", s.name},
          {"seed", s.seed},
          {"fps", s.fps},
          {"frame", "world: x, y on the floor, z up [m]"},
          {"floor_z", 0.0},
          {"boxes", boxes},
          {"camera",
           {{"height_m", s.camera_height_m},
            {"pitch_rad", s.camera_pitch_rad},
            {"intrinsics",
             {{"fx", k.fx},
              {"fy", k.fy},
              {"cx", k.cx},
              {"cy", k.cy},
              {"width", k.width},
              {"height", k.height}}}}},
          {"people", s.people.size()}};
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
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream poses(fs::path(a.out) / "poses.txt"), gt(fs::path(a.out) / "gt.csv");
  if (ec || !poses || !gt) {
    std::cerr << "pptrack simulate: " << a.out << ": cannot write there\n";
    return 2;
  }
  poses << "# T_world_camera (optical frame) per frame: t tx ty tz qx qy qz qw\n";
  gt << GroundTruthCsvHeader() << "\n";
  Frame frame;
  std::vector<GroundTruth> truth;
  while (sim->Next(&frame, &truth)) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.pcd", frame.index);
    const std::string path = (fs::path(a.out) / name).string();
    if (pcl::io::savePCDFileBinaryCompressed(path, *frame.cloud) != 0) {
      std::cerr << "pptrack simulate: " << path << ": cannot write\n";
      return 1;
    }
    poses << TumPoseLine(frame.stamp_s, *frame.T_world_camera) << "\n";
    for (const auto& g : truth) gt << GroundTruthCsvRow(g) << "\n";
  }
  std::ofstream(fs::path(a.out) / "scene.json") << SceneJson(sim->scenario()).dump(2) << "\n";
  std::cerr << "pptrack simulate: " << sim->frames() << " frames of '" << a.scenario << "' (seed "
            << a.seed << ") in " << a.out << ": frame_NNNNNN.pcd, poses.txt, gt.csv, scene.json\n";
  return 0;
}

struct RenderBenchArgs {
  std::string scenario = "crowd";
  int frames = 30;
  std::string real;
};

int RunRenderBench(const RenderBenchArgs& a) {
  std::string error;
  SimOptions options;
  options.frames = a.frames;
  options.real_people = a.real;
  auto sim = Simulator::Create(a.scenario, options, &error);
  if (!sim) {
    std::cerr << "pptrack bench render: " << error << "\n";
    return 2;
  }
  std::vector<double> ms;
  std::vector<int> in_view;
  Frame frame;
  std::vector<GroundTruth> truth;
  while (true) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!sim->Next(&frame, &truth)) break;
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    in_view.push_back(int(
        std::count_if(truth.begin(), truth.end(), [](const GroundTruth& g) { return g.has_box; })));
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  std::printf("render '%s' %s: %zu frames 640x480, %zu people in the scene, median %.1f in view\n",
              a.scenario.c_str(), a.real.empty() ? "(procedural people)" : "(real people)",
              ms.size(), sim->scenario().people.size(),
              double(*std::next(in_view.begin(), in_view.size() / 2)));
  std::printf("  ms per frame (render + colour image, one core): median %.2f, min %.2f, max %.2f\n",
              sorted[sorted.size() / 2], sorted.front(), sorted.back());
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
