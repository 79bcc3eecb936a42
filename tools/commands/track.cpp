// `pptrack track` and `pptrack eval`.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "mapping/navigation.hpp"
#include "pipeline/bench/tracker_bench.hpp"
#include "pipeline/files.hpp"
#include "pipeline/io/tum_source.hpp"
#if PPTRACK_HAVE_ROS
#include "pipeline/io/ros/result_bag.hpp"
#endif
#include "pipeline/open_source.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/report/mot_io.hpp"
#include "pipeline/report/output.hpp"
#include "pipeline/report/track_outputs.hpp"
#include "pipeline/report/viewer.hpp"
#include "pipeline/run.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/source.hpp"
#include "pipeline/stop.hpp"
#include "tools/cli_common.hpp"
#include "tools/config_file.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct TrackArgs {
  std::string input = "sim:normal";
  std::string out = "out/track";
  std::string poses;
  double fps = 30.0;
  double stall_timeout_s = 10.0;  // 0: wait for ever
  Settings settings;              // every stage's settings (pipeline/settings.hpp)
  std::string config_path;        // read before parsing (ExpandConfig); declared for --help
  std::string config_yaml;        // every option's value in use, written to the results
  bool map = false;               // map.bt, map.png, commands.jsonl
  bool drive = true;              // the simulator executes the commands
  bool realtime = false;          // play back at the recorded speed
  bool live = false;              // play a recording as a live sensor: newest frame wins
  bool progress = true;           // a progress line on a terminal
  std::string video;              // --video FILE
  int snapshots = 12;             // annotated frames kept in frames/ for `pptrack report`
  bool view = false;              // a live PCLVisualizer window
  std::string view_shot;          // the window's last view, saved at the end
  std::string bag_out;            // --bag-out FILE.bag: the results as the ROS node publishes
};

int RunTrack(const TrackArgs& a, const std::vector<RunSink*>& extra_sinks = {}) {
  auto fail = [](int code, const std::string& error) {
    std::cerr << "pptrack track: " << error << "\n";
    return code;
  };
  TrackingConfig cfg;
  std::string error;
  if (!a.settings.Resolve(&cfg, &error)) return fail(2, error);
  auto tracking = PeopleTracking::Create(cfg, &error);
  if (!tracking) return fail(2, error);
  if (!(a.stall_timeout_s >= 0)) return fail(2, "--stall-timeout must be >= 0 s (0: no timeout)");
  if (!(a.fps > 0)) return fail(2, "--fps: must be > 0");
  auto source = OpenSource(a.input, cfg.detection.intrinsics, a.fps, &error);
  if (!source) return fail(1, error);
  if (a.live && a.realtime)
    return fail(2,
                "--live and --realtime exclude each other (--live already plays at the recorded "
                "pace)");
  if (a.live) source = AsLiveSensor(std::move(source));
  // Also without a timeout (0): a stop then ends a read that hangs.
  source = WithStallTimeout(std::move(source), a.stall_timeout_s);
  RunOptions run;
  run.realtime = a.realtime;
  run.drive = a.drive;
  if (!a.poses.empty() && (!ReadTumPoses(a.poses, &run.poses, &error) ||
                           !CheckPoses(run.poses, source->size(), a.poses, &error)))
    return fail(2, error);
  std::unique_ptr<LiveViewer> viewer;
  if (a.view || !a.view_shot.empty()) {
    viewer = LiveViewer::Create(960, 720, &error);
    if (!viewer) return fail(2, error);
  }
  std::unique_ptr<Navigator> navigator;
  if (a.map) {
    navigator = Navigator::Create(a.settings.navigation, &error);
    if (!navigator) return fail(2, error);
  }
#if !PPTRACK_HAVE_ROS
  if (!a.bag_out.empty())
    return fail(2, "--bag-out: this pptrack was built without ROS (scripts/setup installs it)");
#endif
  TrackOutputOptions files;
  files.dir = a.out;
  files.config_yaml = a.config_yaml;
  files.navigation = a.map;
  files.video = a.video;
  files.video_fps = a.fps;
  files.snapshots = a.snapshots;
  if (a.snapshots < 0) return fail(2, "--snapshots must be >= 0");
  if (!a.video.empty() && !TrackVideo::Create(a.video, a.fps, &error)) return fail(2, error);
  auto outputs = TrackOutputs::Open(files, navigator.get(), &error);
  if (!outputs) return fail(1, error);
  std::unique_ptr<RunSink> bag_out;  // after the outputs: the bag may go into OUT
#if PPTRACK_HAVE_ROS
  if (!a.bag_out.empty()) {
    // In odom: the world frame of a bag: input (world= default) and of simulate --bag's /tf.
    bag_out = OpenResultBag(a.bag_out, navigator.get(), "odom", &error);
    if (!bag_out) return fail(1, error);
  }
#endif

  std::vector<RunSink*> sinks = outputs->sinks();
  std::unique_ptr<RunSink> progress;
  if (a.progress && isatty(fileno(stderr))) {  // quiet in logs
    progress = ProgressSink("pptrack track", source->size(), stderr);
    sinks.push_back(progress.get());
  }
  std::optional<ViewerSink> window;
  if (viewer) sinks.push_back(&window.emplace(*viewer));
  if (bag_out) sinks.push_back(bag_out.get());
  sinks.insert(sinks.end(), extra_sinks.begin(), extra_sinks.end());
  run.log = [](const std::string& line) { std::cerr << "pptrack track: " << line << "\n"; };
  const RunSummary s = RunTracking(*source, *tracking, navigator.get(), sinks, run);

  int failed = s.failed;
  std::string written = outputs->Written();
  if (bag_out) written += ", " + bag_out->Written();
  if (viewer && !a.view_shot.empty()) {
    if (viewer->SaveScreenshot(a.view_shot, &error)) {
      written += ", " + a.view_shot;
    } else {
      std::cerr << "pptrack track: " << error << "\n";
      ++failed;
    }
  }
  if (s.sink_stopped)
    std::cerr << "pptrack track: the viewer window was closed after " << s.frames
              << " frames; the results are complete up to there\n";
  const int target = cfg.tracker.target_id;
  if (target > 0 && !tracking->TrackExisted(target))
    return fail(1, "--target " + std::to_string(target) + ": no track " + std::to_string(target) +
                       " was ever created");
  std::cerr << "pptrack track: " << s.frames << " frames, " << failed
            << " failed, target tracked in " << s.target_frames << "; results in " << a.out << ": "
            << written << "\n";
  if (failed && !s.first_errors.empty()) {
    std::cerr << "pptrack track: first failure(s):";
    for (const std::string& e : s.first_errors) std::cerr << "\n  " << e;
    std::cerr << "\n";
  }
  if (s.live)
    std::fprintf(
        stderr,
        "pptrack track: live input: %zu frame(s) dropped (the pipeline was slower than the "
        "sensor; the newest frame wins); latency sensor to result: median %.1f ms, 95th "
        "percentile %.1f ms, max %.1f ms\n",
        s.dropped, s.latency_median_ms, s.latency_p95_ms, s.latency_max_ms);
  if (!s.write_errors.empty()) {
    std::cerr << "pptrack track: could not write the results, the run ended after " << s.frames
              << " frames: " << s.write_errors.front();
    for (std::size_t k = 1; k < s.write_errors.size(); ++k)
      std::cerr << "\n  and: " << s.write_errors[k];
    std::cerr << "\npptrack track: the files listed above hold whole records up to there\n";
    return 1;
  }
  if (!s.stalled.empty()) {
    std::cerr << "pptrack track: the input stalled after " << s.frames
              << " frames; the results above are complete up to there\n";
    return 1;
  }
  if (!s.gone.empty()) {
    std::cerr << "pptrack track: the input is gone after " << s.frames
              << " frames; the results above are complete up to there\n";
    return 1;
  }
  if (s.stopped) {
    std::cerr << "pptrack track: stopped by " << StopSignalName(StopSignal()) << " after "
              << s.frames << " frames; the results above are complete up to there\n";
    return 128 + StopSignal();
  }
  return failed ? 1 : 0;
}

struct EvalArgs {
  std::string gt, tracks;
  float threshold = 0.5f;
  float min_visible = 0.25f;
  bool drop_below = false;
};

int RunEval(const EvalArgs& a) {
  std::vector<MotObject> gt, hyp;
  std::string error;
  const BelowVisible below = a.drop_below ? BelowVisible::kDrop : BelowVisible::kIgnore;
  if (!ReadGroundTruthCsv(a.gt, a.min_visible, &gt, &error, below) ||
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
  std::printf("  matched within %.2f m on the floor; ground truth under %.0f %% visible %s\n",
              a.threshold, 100 * a.min_visible,
              a.drop_below ? "left out (a track on it is a false positive)"
                           : "is an ignore region (a track on it is neither right nor wrong)");
  return 0;
}

struct TrackerBenchArgs {
  int people = 10;
  int particles = 100;
  int frames = 10000;
};

int RunTrackerBench(const TrackerBenchArgs& a) {
  if (a.people < 1 || a.particles < 2 || a.frames < 10) {
    std::cerr << "pptrack bench tracker: need --people >= 1, --particles >= 2, --frames >= 10\n";
    return 2;
  }
  const TrackerBenchFigures f = MeasureTrackerUpdates(a.people, a.particles, a.frames);
  std::printf("tracker update, %d people, %d particles each, %d frames (one core):\n", a.people,
              a.particles, a.frames);
  std::printf("  ms per update: median %.3f, 99th percentile %.3f\n", f.median_ms, f.p99_ms);
  std::printf("  live tracks at the end: %zu; RSS after 1000 frames %.1f MB, at the end %.1f MB\n",
              f.live_tracks, f.rss_mb_at_1000, f.rss_mb_end);
  return 0;
}

struct SoakArgs {
  int frames = 10000;
  int every = 500;
  std::uint32_t seed = 1;
  std::string out = "out/soak";
  bool map = true;
};

// `pptrack bench soak`: the whole `track` run (detection, tracking, map, every output file) on
// the simulator's `soak` scenario — six people walking in a room for as long as asked — with
// the process's resident memory and the live tracks sampled as it goes (issue 10).
int RunSoak(const SoakArgs& a) {
  if (a.frames < 100 || a.every < 1) {
    std::cerr << "pptrack bench soak: need --frames >= 100 and --every >= 1\n";
    return 2;
  }
  TrackArgs t;
  t.input = "sim:soak?frames=" + std::to_string(a.frames) + "&seed=" + std::to_string(a.seed);
  t.out = a.out;
  t.map = a.map;
  t.drive = false;  // the scenario's robot creeps forward by itself
  std::string error;
  RecordFile csv;  // a sample at a time, checked (the run itself locks the folder)
  if (!MakeDirectories(a.out, &error) ||
      !csv.Open((fs::path(a.out) / "soak.csv").string(), &error) ||
      !csv.Write("frame,t,rss_mb,live_tracks,confirmed_tracks,people_present,people_in_view,"
                 "ms_per_frame\n",
                 &error)) {
    std::cerr << "pptrack bench soak: " << error << "\n";
    return 1;
  }
  std::printf("soak: %d frames of sim:soak (seed %u), detection + tracking%s, one core\n", a.frames,
              a.seed, a.map ? " + map" : "");
  std::printf("%8s %8s %8s %6s %10s %8s %8s %9s\n", "frame", "t [s]", "RSS [MB]", "live",
              "confirmed", "present", "in view", "ms/frame");
  // Growth is judged from the end of the first minute (30 fps), or of the first third of a
  // shorter run, when start-up allocations are over.
  const int reference = std::min(30 * 60, a.frames / 3);
  SoakSampler sampler(a.every, a.frames, reference, [&csv](const SoakSample& s) {
    std::printf("%8d %8.1f %8.1f %6d %10d %8d %8d %9.1f\n", s.frame, s.t, s.rss_mb, s.live,
                s.confirmed, s.present, s.in_view, s.ms_per_frame);
    std::fflush(stdout);
    char row[160];
    std::snprintf(row, sizeof(row), "%d,%.3f,%.1f,%d,%d,%d,%d,%.2f\n", s.frame, s.t, s.rss_mb,
                  s.live, s.confirmed, s.present, s.in_view, s.ms_per_frame);
    std::string e;
    if (!csv.failed() && !csv.Write(row, &e)) std::cerr << "pptrack bench soak: " << e << "\n";
  });
  int code = RunTrack(t, {&sampler});
  if (!csv.Close(&error)) code = 1;
  const double peak = sampler.peak_mb, at_minute = sampler.reference_mb, last_rss = sampler.last_mb,
               total_ms = sampler.total_ms;
  const int max_live = sampler.max_live, max_excess = sampler.max_excess, frames = sampler.frames,
            present_max = sampler.present_max;
  std::printf(
      "soak: %d frames, %.1f ms per frame; RSS peak %.1f MB, %.1f MB at frame %d, %.1f MB at "
      "the end (%+.1f MB since frame %d); live tracks at most "
      "%d with %d people present (at most %+d beyond them); samples in %s/soak.csv\n",
      frames, frames ? total_ms / frames : 0.0, peak, at_minute, reference, last_rss,
      last_rss - at_minute, reference, max_live, present_max, max_excess, a.out.c_str());
  return code;
}

}  // namespace

void AddSoakBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<SoakArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "soak", "A long track run on the simulator: resident memory and live tracks over time");
  cmd->add_option("--frames", args->frames, "frames (30 per second)")->capture_default_str();
  cmd->add_option("--every", args->every, "print a sample every K frames")->capture_default_str();
  cmd->add_option("--seed", args->seed, "scenario seed")->capture_default_str();
  cmd->add_option("--out", args->out, "the run's output directory (soak.csv too)")
      ->capture_default_str();
  cmd->add_flag("!--no-map", args->map, "without the OctoMap / navigation stage");
  cmd->callback([args, exit_code] { *exit_code = RunSoak(*args); });
}

void AddTrackerBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<TrackerBenchArgs>();
  CLI::App* cmd = bench->add_subcommand("tracker", "Tracker update time and memory");
  cmd->add_option("--people", args->people, "people in view")->capture_default_str();
  cmd->add_option("--particles", args->particles, "particles per person")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunTrackerBench(*args); });
}

void AddTrackCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app->add_subcommand(
      "track", "Detect and track people in the world frame; one of them is the target");
  // A flag given twice (by --config and on the command line) keeps the last: the command line.
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd->add_option("--config", args->config_path,
                  "YAML file of these options (option: value, names as the flags without --, "
                  "optionally in sections); flags override it; `pptrack config dump` prints one");
  cmd->add_option(
         "input", args->input,
         "PCD file, directory of PCD files, TUM RGB-D sequence directory, openni2[:URI|FILE.oni] "
         "(a live OpenNI2 device, e.g. openni2:pptrack-sim://normal?seed=1 under "
         "scripts/openni2-sim, "
         "or a recording), bag:FILE.bag[?topic=T&color=C&world=F] (a ROS 1 bag: PointCloud2 or "
         "depth "
         "images), or sim:SCENARIO?seed=N")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_option(
      "--poses", args->poses,
      "T_world_camera per frame (TUM: t tx ty tz qx qy qz qw); default: the frame's own "
      "pose, else a floor frame fixed at the first frame");
  cmd->add_option("--fps", args->fps, "stamps = index / fps for files without a grabber time")
      ->capture_default_str();
  cmd->add_option("--stall-timeout", args->stall_timeout_s,
                  "end the run when the input delivers no frame for this long [s]; 0: wait")
      ->capture_default_str();
  cmd->add_flag("--map", args->map,
                "build the OctoMap and drive: also writes map.bt, map.png, commands.jsonl");
  cmd->add_option("--video", args->video,
                  "also write the RGB stream with boxes, ids, the target and its similarity "
                  "(.mp4 or .avi; frame rate --fps)");
  cmd->add_option("--snapshots", args->snapshots,
                  "annotated frames kept in OUT/frames/, spread over the run (pptrack report "
                  "shows them); 0: none")
      ->capture_default_str();
  cmd->add_option("--bag-out", args->bag_out,
                  "also write the results into a ROS 1 bag as the pptrack_ros node publishes "
                  "them (/pptrack/people, markers, target, map; /cmd_vel), in odom, to replay in "
                  "RViz beside the input");
  cmd->add_flag("--realtime", args->realtime,
                "play the input back at its recorded speed (stamps), not as fast as possible");
  cmd->add_flag("--view", args->view,
                "a live 3-D window (PCLVisualizer): the cloud, each person's box and id, the "
                "tracks' paths; closing it ends the run with its results written");
  cmd->add_option("--view-shot", args->view_shot,
                  "save the window's last view as a PNG at the end (implies --view)");
  cmd->add_flag("--live", args->live,
                "play the input as a live sensor would deliver it: at its recorded pace, the "
                "newest frame winning when processing is slower (dropped frames and latency "
                "reported); openni2 devices are always live, .oni recordings play every frame");
  cmd->add_flag("!--no-progress", args->progress,
                "no progress line (shown only when stderr is a terminal)");
  cmd->add_flag("!--no-drive", args->drive,
                "with --map on sim: write the commands but keep the scripted robot path");
  AddSettings(cmd, &args->settings, SettingSections());
  // Sections of the config file (and of --help) of the command's own options; the settings'
  // options are in their sections already.
  const std::vector<std::pair<const char*, std::vector<const char*>>> groups = {
      {kRunGroup, {"input", "out", "poses", "fps", "stall-timeout", "realtime", "live"}},
      {kOutputGroup, {"video", "snapshots", "view", "view-shot", "bag-out", "no-progress"}},
      {kMapGroup, {"map", "no-drive"}},
  };
  for (const auto& [group, names] : groups)
    for (const char* name : names)
      if (CLI::Option* o = cmd->get_option_no_throw(
              std::string(name == std::string("input") ? "" : "--") + name))
        o->group(group);
  cmd->callback([args, exit_code, cmd] {
    args->config_yaml = "# input: " + args->input +
                        "  (repeat the run: pptrack track INPUT --config config.yaml)\n" +
                        ConfigYaml(*cmd, false);
    *exit_code = RunTrack(*args);
  });
}

void AddEvalCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app->add_subcommand("eval", "CLEAR MOT and IDF1 of tracks against ground truth");
  cmd->add_option("--gt", args->gt, "gt.csv (pptrack simulate / track on sim:)")->required();
  cmd->add_option("--tracks", args->tracks, "tracks_mot.csv (pptrack track)")->required();
  cmd->add_option("--threshold", args->threshold, "match distance on the floor [m]")
      ->capture_default_str();
  cmd->add_option("--min-visible", args->min_visible,
                  "ground truth counts when at least this fraction is visible; under it, it is an "
                  "ignore region (MOTChallenge): a track on it is neither a true nor a false "
                  "positive, and it is no miss")
      ->capture_default_str();
  cmd->add_flag("--drop-below-visible", args->drop_below,
                "leave ground truth under --min-visible out instead, as the evaluation did "
                "before ignore regions: a track on it is a false positive");
  cmd->callback([args, exit_code] { *exit_code = RunEval(*args); });
}

void AddConfigCommand(CLI::App* app, int* exit_code) {
  CLI::App* config = app->add_subcommand("config", "Configuration files");
  config->require_subcommand(1);
  CLI::App* dump = config->add_subcommand(
      "dump", "Print a YAML file of every `pptrack track` option with its default and meaning");
  dump->callback([app, exit_code] {
    std::cout << ConfigYaml(*app->get_subcommand("track"), true);
    *exit_code = 0;
  });
}

}  // namespace pptrack::cli
