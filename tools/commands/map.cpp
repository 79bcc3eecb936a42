// `pptrack plan`, `pptrack bench map` and `pptrack bench follow`: the map, BFS, and the robot
// driving itself in the simulator (pipeline/bench: map_bench, follow_trial).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "mapping/bfs.hpp"
#include "mapping/navigation.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/bench/follow_trial.hpp"
#include "pipeline/bench/map_bench.hpp"
#include "pipeline/bench/parallel.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct PlanArgs {
  std::string map, from, to;
  TraversabilityConfig traversability;
};

int RunPlan(const PlanArgs& a) {
  const auto from = ParseNumberList(a.from, 2), to = ParseNumberList(a.to, 2);
  if (!from || !to) {
    std::cerr << "pptrack plan: --from and --to take x,y in metres (e.g. 1.5,-0.2)\n";
    return 2;
  }
  std::string error;
  if (!a.traversability.IsValid(&error)) {
    std::cerr << "pptrack plan: " << error << "\n";
    return 2;
  }
  auto map = OccupancyMap::Load(a.map, OccupancyConfig{}, &error);
  if (!map) {
    std::cerr << "pptrack plan: " << error << "\n";
    return 2;
  }
  const BoolGrid grid = Traversable(map->Project(), a.traversability);
  const Plan p = PlanBfs(grid, {(*from)[0], (*from)[1]}, {(*to)[0], (*to)[1]});
  if (!p.reachable) {
    std::cerr << "pptrack plan: unreachable: " << p.reason << "\n";
    return 1;
  }
  std::printf("# BFS path, %d moves, %.2f m (cells of %.2f m; x y in metres)\n", p.steps,
              p.length_m, grid.geometry.resolution);
  for (const auto& q : p.points) std::printf("%.3f %.3f\n", q.x(), q.y());
  return 0;
}

// ---- bench map ----------------------------------------------------------------------------

int RunMapBench(int repeats) {
  std::string error;
  // 1. Insertion of one filtered VGA frame: the real recording when present, else a simulated one.
  std::string what;
  const std::string pcd = DataDir() + "/pcl/five_people.pcd";
  Frame frame;
  if (LoadPcdFrame(pcd, CameraIntrinsics{}, &frame, &error)) {
    what = "five_people.pcd";
  } else {
    auto sim = Simulator::Create("crowd", SimOptions{}, &error);
    std::vector<GroundTruth> truth;
    sim->Next(&frame, &truth);
    what = "sim:crowd frame 0 (" + pcd + " not found)";
  }
  std::printf("OctoMap insertion (0.05 m tree, 5 m max range, ray casting), %s, %d repeats:\n",
              what.c_str(), repeats);
  for (float leaf : {0.06f, 0.05f}) {
    std::vector<Eigen::Vector3f> pts;
    Eigen::Isometry3f T;
    if (!FilteredWorldPoints(frame, leaf, &pts, &T, &error)) {
      std::cerr << "pptrack bench map: " << error << "\n";
      return 2;
    }
    const InsertionFigures f = MeasureInsertion(pts, T.translation(), repeats);
    std::printf(
        "  voxel %.2f m (%zu points): a ray per point (OctoMap's default) %.1f ms, a ray per "
        "end voxel (pptrack) %.1f ms, ratio %.2f; floor cells equal %.2f %%; tree %.2f MB; "
        "amortised over map_every = %d frames: %.1f ms\n",
        double(leaf), pts.size(), f.ms[0], f.ms[1], f.ms[1] / f.ms[0], 100.0 * f.floor_cells_equal,
        f.tree_bytes / 1048576.0, NavigationConfig{}.map_every,
        f.ms[1] / NavigationConfig{}.map_every);
  }

  // 2. BFS on a 1000 × 1000 grid, 20 % random obstacles, corner to corner.
  Plan p;
  const double bfs_ms = MeasureBfs(repeats, &p);
  std::printf("BFS, 1000 x 1000 grid, 20 %% obstacles, corner to corner: %.1f ms (%s, %d moves)\n",
              bfs_ms, p.reachable ? "reached" : "unreachable", p.steps);

  // 3. The map of a 20 × 20 m floor at 0.05 m.
  const FloorMapFigures m = MeasureFloorMap();
  std::printf(
      "20 x 20 m floor at 0.05 m from %d views (voxel 0.06 m): tree %.1f MB (%zu leaves), floor "
      "grid %d x %d with %.0f m^2 known (%.0f m^2 traversable); %.1f ms per view; projection "
      "%.1f ms from every leaf (as after an insertion at once), inflation %.1f ms\n",
      m.views, m.tree_mb, m.leaves, m.width, m.height, m.known_m2, m.free_m2, m.insert_ms_per_view,
      m.project_ms, m.inflate_ms);
  std::printf(
      "one view more, spread as track --map inserts it: %.1f ms (OctoMap's insertPointCloud of "
      "it: %.1f ms, ratio %.2f); the floor grid projected again where it changed %.1f ms, from "
      "every leaf %.1f ms (ratio %.3f), the same grid: %s\n",
      m.spread_ms, m.octomap_ms, m.octomap_ms > 0 ? m.spread_ms / m.octomap_ms : 0.0,
      m.reproject_ms, m.project_all_ms,
      m.project_all_ms > 0 ? m.reproject_ms / m.project_all_ms : 0.0, m.same_grid ? "yes" : "NO");
  return m.same_grid ? 0 : 1;
}

// ---- bench follow -------------------------------------------------------------------------

struct FollowArgs {
  int trials = 10;
  int jobs = DefaultJobs();
  std::vector<std::string> scenarios{"follow", "loss"};
  NavigationConfig nav;
};

int RunFollowBench(const FollowArgs& a) {
  std::string error;
  if (!a.nav.IsValid(&error)) {
    std::cerr << "pptrack bench follow: " << error << "\n";
    return 2;
  }
  std::printf(
      "closed loop in the simulator: the robot drives on pptrack's commands (follow "
      "distance %.2f m, alpha = %d, radius %.2f m)\n",
      a.nav.control.follow_distance_m, a.nav.control.action_frames,
      a.nav.traversability.robot_radius_m);
  std::printf("  %-8s %5s %9s %14s %11s %7s %11s %14s\n", "scenario", "seed", "in view",
              "median dist m", "collisions", "losses", "reacquired", "search frames");
  for (const std::string& name : a.scenarios) {
    if (name != "follow" && name != "loss") {
      std::cerr << "pptrack bench follow: scenario must be follow or loss, not '" << name << "'\n";
      return 2;
    }
  }
  // Trials are independent: a pool of `jobs` threads takes them in order; rows print in order.
  std::vector<std::pair<std::string, int>> work;
  for (const std::string& name : a.scenarios)
    for (int s = 1; s <= a.trials; ++s) work.emplace_back(name, s);
  std::vector<FollowTrial> results(work.size());
  std::vector<double> seconds(work.size());
  RunInPool(work.size(), a.jobs, [&](std::size_t i) {
    const auto t0 = Clock::now();
    results[i] = RunFollowTrial(work[i].first, std::uint32_t(work[i].second), a.nav);
    seconds[i] = MsSince(t0) / 1000;
  });
  int follow_ok = 0, loss_ok = 0, loss_contacts = 0;
  for (std::size_t i = 0; i < work.size(); ++i) {
    const FollowTrial& f = results[i];
    const std::string& scenario = work[i].first;
    if (!f.error.empty()) {
      std::cerr << "pptrack bench follow: " << f.error << "\n";
      return 2;
    }
    std::printf("  %-8s %5d %8.1f%% %14.2f %11d %7d %11d %14d   (%.0f s) %s\n", scenario.c_str(),
                work[i].second, 100 * f.in_view, f.median_distance, f.collisions, f.losses,
                f.reacquired, f.search_frames, seconds[i], f.first_collision.c_str());
    const bool ok = FollowTrialSucceeded(scenario, f, a.nav);
    if (scenario == "follow")
      follow_ok += ok;
    else
      loss_ok += ok, loss_contacts += f.collisions;
  }
  std::printf(
      "follow: %d of %d trials in view >= 95 %%, median distance within 0.2 m of %.2f, no "
      "collision; loss: %d of %d re-acquired after every loss (%d contacts)\n",
      follow_ok, a.trials, a.nav.control.follow_distance_m, loss_ok, a.trials, loss_contacts);
  return 0;
}

}  // namespace

void AddPlanCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app->add_subcommand("plan", "BFS path on a saved map (map.bt of pptrack track --map)");
  cmd->add_option("--map", args->map, "OctoMap .bt file")->required();
  cmd->add_option("--from", args->from, "start x,y [m]")->required();
  cmd->add_option("--to", args->to, "goal x,y [m]")->required();
  cmd->add_option("--robot-radius", args->traversability.robot_radius_m, "obstacle inflation [m]")
      ->capture_default_str();
  cmd->add_flag("--unknown-free", args->traversability.unknown_traversable,
                "unknown cells are traversable");
  cmd->callback([args, exit_code] { *exit_code = RunPlan(*args); });
}

void AddMapBench(CLI::App* bench, int* exit_code) {
  auto repeats = std::make_shared<int>(5);
  CLI::App* cmd = bench->add_subcommand("map", "OctoMap insertion, BFS, map memory");
  cmd->add_option("--repeats", *repeats, "repeats per figure")->capture_default_str();
  cmd->callback([repeats, exit_code] { *exit_code = RunMapBench(std::max(1, *repeats)); });
}

void AddFollowBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<FollowArgs>();
  CLI::App* cmd = bench->add_subcommand("follow", "Closed-loop following and search, per trial");
  cmd->add_option("--trials", args->trials, "seeds per scenario")->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "trials run at once (threads)")->capture_default_str();
  cmd->add_option("--scenarios", args->scenarios, "follow, loss")->delimiter(',');
  cmd->add_option("--follow-distance", args->nav.control.follow_distance_m, "[m]")
      ->capture_default_str();
  cmd->add_option("--action-frames", args->nav.control.action_frames, "alpha")
      ->capture_default_str();
  cmd->add_flag("--unknown-free", args->nav.traversability.unknown_traversable,
                "unknown cells are traversable");
  cmd->callback([args, exit_code] { *exit_code = RunFollowBench(*args); });
}

}  // namespace pptrack::cli
