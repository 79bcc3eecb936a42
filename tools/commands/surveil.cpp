// Cooperative surveillance (cooperative-surveillance.txt §2–§3) end to end:
//   `pptrack surveil`            one process, no broker (a laptop demo);
//   `pptrack bench surveil`      its figures over seeded trials;
//   `pptrack centre` / `robot`   the control centre and the robot as processes on an MQTT
//                                broker (with `pptrack fixedcam sim:surveil --mqtt` as the camera).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "pipeline/bench/camera_speed.hpp"
#include "pipeline/files.hpp"
#include "pipeline/surveil/processes.hpp"
#include "tools/cli_common.hpp"
#include "tools/surveil_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

void PrintTrial(const SurveilTrial& r) { std::printf("%s", SurveilTrialLine(r).c_str()); }

bool WriteText(const fs::path& path, const std::string& text, const std::string& who) {
  std::string error;
  if (WriteTextFile(path.string(), text, &error)) return true;
  std::cerr << "pptrack " << who << ": " << error << "\n";
  return false;
}

/// A process's log line on stderr: "pptrack WHO: line".
ProcessLog LogAs(const std::string& who) {
  return [who](const std::string& line) {
    std::fprintf(stderr, "pptrack %s: %s\n", who.c_str(), line.c_str());
  };
}

struct SurveilArgs {
  std::uint32_t seed = 1;
  int trials = 10;
  std::string out = "out/surveil";
  std::string video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  int hog_frames = 40;
};

// One real camera at its own resolution: the station and OpenCV's HOG on the same frames.
int CameraSpeed(const SurveilArgs& a) {
  std::string error;
  CameraSpeedFigures f;
  if (!MeasureCameraSpeed(a.video, a.hog_frames, &f, &error)) {
    if (!f.opened) {
      std::printf("camera speed: skipped (%s; Debian package opencv-doc has vtest.avi)\n",
                  error.c_str());
      return 0;
    }
    std::cerr << "pptrack bench surveil: " << error << "\n";
    return 1;
  }
  std::printf(
      "camera speed on %s (%zu frames %dx%d, one core): station (MOG2 blobs + contact points + "
      "colour models) %.2f ms per frame median = %.0f frames/s; on the first %zu frames %.2f ms "
      "vs OpenCV's HOG people detector %.1f ms (ratio %.3f)\n",
      a.video.c_str(), f.frames, f.width, f.height, f.station_ms, 1000.0 / f.station_ms,
      f.hog_frames, f.station_first_ms, f.hog_ms, f.station_first_ms / f.hog_ms);
  return 0;
}

int RunSurveil(const SurveilArgs& a) {
  std::string lock_error;
  const auto lock = OutputLock::Acquire(a.out, &lock_error);  // makes the folder; one run in it
  if (!lock) {
    std::cerr << "pptrack surveil: " << lock_error << "\n";
    return 1;
  }
  const SurveilScene scene = MakeSurveilScene(a.seed);
  SurveilOptions o;
  o.strip_path = (fs::path(a.out) / "strip.png").string();
  o.frames_csv = (fs::path(a.out) / "frames.csv").string();
  SurveilTrial r;
  std::string error;
  if (!RunSurveilTrial(scene, o, &r, &error)) {
    std::cerr << "pptrack surveil: " << error << "\n";
    return 1;
  }
  PrintTrial(r);
  std::printf(
      "per frame: camera + centre %.2f ms, robot %.2f ms (rendering excluded)\n%s: "
      "result.json, frames.csv, strip.png (fixed camera | robot)\n",
      r.fixed_ms, r.robot_ms, a.out.c_str());
  if (!WriteText(fs::path(a.out) / "result.json", SurveilTrialJson(r), "surveil")) return 1;
  return 0;
}

int RunSurveilBench(const SurveilArgs& a) {
  if (a.trials < 1 || a.trials > 1000 || a.hog_frames < 1) {
    std::cerr << "pptrack bench surveil: --trials must be 1..1000, --hog-frames >= 1\n";
    return 2;
  }
  if (const int status = CameraSpeed(a); status != 0) return status;
  std::vector<double> errors, finds, views, hidden, fixed, robot;
  int right = 0;
  for (int k = 0; k < a.trials; ++k) {
    const SurveilScene scene = MakeSurveilScene(a.seed + std::uint32_t(k));
    SurveilTrial r;
    std::string error;
    if (!RunSurveilTrial(scene, SurveilOptions{}, &r, &error)) {
      std::cerr << "pptrack bench surveil: " << error << "\n";
      return 1;
    }
    PrintTrial(r);
    errors.push_back(r.handoff_error_m);
    fixed.push_back(r.fixed_ms);
    hidden.push_back(r.hidden_in_view);
    robot.push_back(r.robot_ms);
    if (r.found_t >= 0 && r.found_right) {
      ++right;
      finds.push_back(r.time_to_find_s);
      views.push_back(r.in_view);
    }
    std::fflush(stdout);
  }
  std::printf(
      "bench surveil: %d trials; found the intruder in %d; median hand-off localisation error "
      "%.2f m; median time to find %.1f s; median fraction in view after the find %.0f %%; while "
      "the camera cannot see the intruder the robot has it in view %.0f %% (median); per frame "
      "camera + centre %.2f ms, robot %.2f ms (median)\n",
      a.trials, right, Median(errors), finds.empty() ? -1.0 : Median(finds),
      views.empty() ? 0.0 : 100 * Median(views), 100 * Median(hidden), Median(fixed),
      Median(robot));
  return 0;
}

// --- the processes ----------------------------------------------------------------------------

struct ProcessArgs {
  std::string source = "sim:surveil", tags, mqtt = "127.0.0.1:1883", out = "out/robot";
  double pace = 1.0, start_at = 0, idle_s = 3.0, connect_s = 10.0;
  int cameras = 1;
};

int RunCentre(const ProcessArgs& a) {
  std::string error;
  if (a.cameras < 1 || !(a.idle_s > 0) || !(a.connect_s > 0)) {
    std::cerr << "pptrack centre: --cameras >= 1, --idle > 0 and --wait > 0\n";
    return 2;
  }
  if (MqttConfig probe; !ParseBroker(a.mqtt, &probe, &error)) {
    std::cerr << "pptrack centre: " << error << "\n";
    return 2;
  }
  std::vector<TagFix> tags;
  if (!a.tags.empty()) {
    std::uint32_t seed = 0;
    if (a.tags.rfind("sim:", 0) == 0) {
      if (!ParseSurveilSpec(a.tags, &seed, &error)) {
        std::cerr << "pptrack centre: --tags " << error << "\n";
        return 2;
      }
      tags = SceneTagStream(MakeSurveilScene(seed));
    } else if (!ReadTagStream(a.tags, &tags, &error)) {
      std::cerr << "pptrack centre: " << error << "\n";
      return 1;
    }
  }
  Inbox inbox;
  auto link =
      ConnectProcess("centre", a.mqtt, a.connect_s, {MqttTopics::kDetections, MqttTopics::kTags},
                     &inbox, LogAs("centre"), &error);
  if (!link) {
    std::cerr << "pptrack centre: " << error << "\n";
    return 1;
  }
  ControlCentre centre{CentreConfig{}};
  CentreProcessOptions options;
  options.cameras = a.cameras;
  options.idle_s = a.idle_s;
  options.first_wait_s = a.connect_s + a.idle_s + 60;
  const CentreProcessSummary s =
      RunCentreProcess(centre, std::move(tags), inbox, *link, options, LogAs("centre"));
  const bool delivered = DrainLink(*link, 5.0);
  std::printf("centre: %d detection messages, %d dropped, %d hand-offs%s; %d reconnects\n",
              s.messages, s.dropped, s.handoffs, delivered ? "" : " (NOT all acknowledged)",
              link->reconnects());
  return delivered ? 0 : 1;
}

int RunRobot(const ProcessArgs& a) {
  std::string error;
  std::uint32_t seed = 1;
  if (!ParseSurveilSpec(a.source, &seed, &error) || !(a.pace >= 0) || !(a.connect_s > 0)) {
    std::cerr << "pptrack robot: " << (error.empty() ? "--pace >= 0 and --wait > 0" : error)
              << "\n";
    return 2;
  }
  if (MqttConfig probe; !ParseBroker(a.mqtt, &probe, &error)) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 2;
  }
  std::string lock_error;
  const auto lock = OutputLock::Acquire(a.out, &lock_error);  // makes the folder; one run in it
  if (!lock) {
    std::cerr << "pptrack robot: " << lock_error << "\n";
    return 1;
  }
  const SurveilScene scene = MakeSurveilScene(seed);
  auto run =
      RobotRun::Create(scene, RobotConfig{}, (fs::path(a.out) / "frames.csv").string(), &error);
  if (!run) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 1;
  }
  Inbox inbox;
  auto link = ConnectProcess("robot", a.mqtt, a.connect_s, {MqttTopics::kHandOff}, &inbox,
                             LogAs("robot"), &error);
  if (!link) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 1;
  }
  const RobotProcessSummary s =
      RunRobotProcess(*run, scene, inbox, *link, Pacer::At(a.start_at, a.pace), LogAs("robot"));
  SurveilTrial r;
  if (!run->Finish(&r, &error)) {
    std::cerr << "pptrack robot: " << error << "\n";
    return 1;
  }
  PrintTrial(r);
  std::printf(
      "robot: %d messages dropped, %d duplicate hand-offs ignored; %d reconnects; %s: "
      "result.json, frames.csv\n",
      s.dropped, s.duplicates, link->reconnects(), a.out.c_str());
  if (!WriteText(fs::path(a.out) / "result.json", SurveilTrialJson(r), "robot")) return 1;
  return 0;
}

}  // namespace

int RunFixedCamSim(const std::string& source, const std::string& mqtt, double pace, double start_at,
                   int frames) {
  std::string error;
  std::uint32_t seed = 1;
  if (!ParseSurveilSpec(source, &seed, &error) || !(pace >= 0) || frames < 0) {
    std::cerr << "pptrack fixedcam: " << (error.empty() ? "--pace >= 0, --frames >= 0" : error)
              << "\n";
    return 2;
  }
  const SurveilScene scene = MakeSurveilScene(seed);
  CameraStation camera(scene.calibration, BlobConfig{});
  if (!camera.WatchEmptyRoom(scene, &error)) {  // the empty room, watched before the trial
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  std::unique_ptr<MqttLink> link;
  Inbox inbox;
  if (!mqtt.empty() && !(link = ConnectProcess("fixedcam", mqtt, ProcessArgs{}.connect_s, {},
                                               &inbox, LogAs("fixedcam"), &error))) {
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  FixedCamProcessSummary sum;
  if (!RunFixedCamProcess(scene, camera, link.get(), Pacer::At(start_at, pace), frames, &sum,
                          &error)) {
    std::cerr << "pptrack fixedcam: " << error << "\n";
    return 1;
  }
  const int n = sum.frames, total = sum.sightings, unsent = sum.unsent;
  std::string where;
  if (link) where = ", published on " + mqtt;
  if (unsent) where += " (" + std::to_string(unsent) + " not sent: the broker was away)";
  std::printf("fixedcam %s: %d frames, %d sightings%s\n", source.c_str(), n, total, where.c_str());
  return 0;
}

void AddSurveilCommands(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<SurveilArgs>();
  CLI::App* cmd = app->add_subcommand(
      "surveil",
      "Cooperative surveillance in one process: corner camera → centre → robot (no broker)");
  cmd->add_option("--seed", args->seed, "the trial (people, walks, robot start)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunSurveil(*args); });

  auto pargs = std::make_shared<ProcessArgs>();
  CLI::App* centre = app->add_subcommand(
      "centre", "The control centre on an MQTT broker: detections + tags in, hand-offs out");
  centre->add_option("--mqtt", pargs->mqtt, "broker HOST[:PORT]")->capture_default_str();
  centre->add_option("--tags", pargs->tags,
                     "tag stream: FILE (t, tag, x, y) or sim:surveil?seed=N");
  centre->add_option("--cameras", pargs->cameras, "cameras reporting each frame")
      ->capture_default_str();
  centre->add_option("--idle", pargs->idle_s, "stop this long after the last message, counted while connected [s]")
      ->capture_default_str();
  centre->add_option("--wait", pargs->connect_s, "give up when no broker answers this long [s]")
      ->capture_default_str();
  centre->callback([pargs, exit_code] { *exit_code = RunCentre(*pargs); });

  auto rargs = std::make_shared<ProcessArgs>();
  CLI::App* robot = app->add_subcommand(
      "robot", "The robot on an MQTT broker: hand-offs in, BFS, search, colour filter, status out");
  robot->add_option("source", rargs->source, "the world: sim:surveil?seed=N")
      ->capture_default_str();
  robot->add_option("--mqtt", rargs->mqtt, "broker HOST[:PORT]")->capture_default_str();
  robot->add_option("--pace", rargs->pace, "simulated seconds per second (0: as fast as it can)")
      ->capture_default_str();
  robot->add_option("--start-at", rargs->start_at,
                    "Unix time [s] at which the simulated clock is 0 (default: now)");
  robot->add_option("--out", rargs->out, "output directory")->capture_default_str();
  robot->add_option("--wait", rargs->connect_s, "give up when no broker answers this long [s]")
      ->capture_default_str();
  robot->callback([rargs, exit_code] { *exit_code = RunRobot(*rargs); });
}

void AddSurveilBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<SurveilArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "surveil", "Seeded surveillance trials: hand-off error, time to find, fraction in view");
  cmd->add_option("--trials", args->trials, "trials (seeds from --seed on)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "first seed")->capture_default_str();
  cmd->add_option("--video", args->video, "the camera-speed part's video")->capture_default_str();
  cmd->add_option("--hog-frames", args->hog_frames, "frames OpenCV's HOG is timed on")
      ->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunSurveilBench(*args); });
}

}  // namespace pptrack::cli
