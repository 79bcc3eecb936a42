// `pptrack plan`, `pptrack bench map` and `pptrack bench follow`: the map, BFS, and the robot
// driving itself in the simulator.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <thread>

#include "filters/voxel_grid.hpp"
#include "mapping/bfs.hpp"
#include "mapping/navigation.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/run.hpp"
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

/// A 20 × 20 m floor with rooms, seen from a grid of spots (8 views each).
SimWorld Floor20() {
  SimWorld w;
  const Rgb c{200, 190, 170};
  const float t = 0.1f, h = 2.5f;
  w.boxes = {{{-t, -t, 0}, {20 + t, 0, h}, c}, {{-t, 20, 0}, {20 + t, 20 + t, h}, c},
             {{-t, 0, 0}, {0, 20, h}, c},      {{20, 0, 0}, {20 + t, 20, h}, c},
             {{10, 0, 0}, {10 + t, 8, h}, c},  {{10, 9.2f, 0}, {10 + t, 20, h}, c},
             {{0, 10, 0}, {8, 10 + t, h}, c},  {{9.2f, 10, 0}, {20, 10 + t, h}, c}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(1.0f, 19.0f);
  for (int k = 0; k < 16; ++k) {
    const float x = u(rng), y = u(rng);
    w.boxes.push_back({{x, y, 0}, {x + 0.8f, y + 0.6f, 0.9f}, {120, 90, 60}});
  }
  return w;
}

int RunMapBench(int repeats) {
  std::string error;
  // 1. Insertion of one filtered VGA frame: the real recording when present, else a simulated one.
  std::vector<Eigen::Vector3f> pts06, pts05;
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  std::string what;
  const std::string pcd = DataDir() + "/pcl/five_people.pcd";
  PipelineConfig cfg;
  Frame frame;
  if (LoadPcdFrame(pcd, cfg.intrinsics, &frame, &error)) {
    what = "five_people.pcd";
  } else {
    auto sim = Simulator::Create("crowd", SimOptions{}, &error);
    std::vector<GroundTruth> truth;
    sim->Next(&frame, &truth);
    what = "sim:crowd frame 0 (" + pcd + " not found)";
  }
  for (float leaf : {0.06f, 0.05f}) {
    PipelineConfig c;
    c.DeriveFromVoxel(leaf);
    auto det = PeopleDetector::Create(c, &error);
    if (!det) {
      std::cerr << "pptrack bench map: " << error << "\n";
      return 2;
    }
    const DetectionResult r = det->Detect(frame);
    if (!r.ok) {
      std::cerr << "pptrack bench map: " << r.error << "\n";
      return 2;
    }
    const Eigen::Isometry3f W = frame.T_world_camera ? *frame.T_world_camera : FloorFrame(r.ground);
    T = W;
    auto& out = leaf == 0.06f ? pts06 : pts05;
    for (const auto& p : *r.filtered) out.push_back(W * p.getVector3fMap());
  }
  std::printf("OctoMap insertion (0.05 m tree, 5 m max range, ray casting), %s, %d repeats:\n",
              what.c_str(), repeats);
  for (const auto* pts : {&pts06, &pts05}) {
    // OctoMap's own default (a ray per point) against pptrack's setting (a ray per end voxel).
    double med[2];
    std::size_t bytes = 0;
    Grid2D floor[2];
    for (int mode = 0; mode < 2; ++mode) {
      std::vector<double> ms;
      for (int k = 0; k < repeats; ++k) {
        OccupancyConfig oc;
        oc.discretize = mode == 1;
        OccupancyMap map(oc);
        const auto t0 = Clock::now();
        map.Insert(*pts, T.translation());
        ms.push_back(MsSince(t0));
        bytes = map.MemoryBytes();
        if (k == 0) floor[mode] = map.Project({-6, -6}, {6, 6});
      }
      med[mode] = Median(ms);
    }
    int same = 0;
    for (std::size_t i = 0; i < floor[0].cells.size(); ++i)
      same += floor[0].cells[i] == floor[1].cells[i];
    std::printf(
        "  voxel %.2f m (%zu points): a ray per point (OctoMap's default) %.1f ms, a ray per "
        "end voxel (pptrack) %.1f ms, ratio %.2f; floor cells equal %.2f %%; tree %.2f MB; "
        "amortised over map_every = %d frames: %.1f ms\n",
        pts == &pts06 ? 0.06 : 0.05, pts->size(), med[0], med[1], med[1] / med[0],
        100.0 * same / double(floor[0].cells.size()), bytes / 1048576.0,
        NavigationConfig{}.map_every, med[1] / NavigationConfig{}.map_every);
  }

  // 2. BFS on a 1000 × 1000 grid, 20 % random obstacles, corner to corner.
  BoolGrid g;
  g.geometry.width = g.geometry.height = 1000;
  g.free.resize(1000000);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  for (auto& f : g.free) f = u(rng) > 0.2f;
  g.free[0] = g.free[999999] = 1;
  std::vector<double> ms;
  Plan p;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = Clock::now();
    p = PlanBfsCells(g, {0, 0}, {999, 999});
    ms.push_back(MsSince(t0));
  }
  std::printf("BFS, 1000 x 1000 grid, 20 %% obstacles, corner to corner: %.1f ms (%s, %d moves)\n",
              Median(ms), p.reachable ? "reached" : "unreachable", p.steps);

  // 3. The map of a 20 × 20 m floor at 0.05 m.
  OccupancyMap map(OccupancyConfig{});
  const SimWorld world = Floor20();
  SimRenderer renderer;
  SensorModel sensor;
  VoxelGrid voxel(VoxelGridConfig{});
  int views = 0;
  double insert_ms = 0;
  for (float x = 2.0f; x < 20.0f; x += 4.0f)
    for (float y = 2.0f; y < 20.0f; y += 4.0f)
      for (int v = 0; v < 8; ++v) {
        Eigen::Isometry3f base = Eigen::Translation3f(x, y, 0) *
                                 Eigen::AngleAxisf(v * float(M_PI) / 4, Eigen::Vector3f::UnitZ());
        const Eigen::Isometry3f Tc = CameraOnBase(base, 1.0f, 0.0f);
        const SimRender r = renderer.Render(world, sensor, Tc, std::uint64_t(++views));
        std::vector<Eigen::Vector3f> pts;  // as the pipeline hands them over: voxel-filtered
        for (const auto& q : voxel.Filter(r.cloud).cloud) pts.push_back(Tc * q.getVector3fMap());
        const auto t0 = Clock::now();
        map.Insert(pts, Tc.translation());
        insert_ms += MsSince(t0);
      }
  const auto tp = Clock::now();
  const Grid2D floor = map.Project();
  const double project_ms = MsSince(tp);
  const auto ti = Clock::now();
  const BoolGrid free = Traversable(floor, TraversabilityConfig{});
  const double inflate_ms = MsSince(ti);
  int known = 0;
  for (Cell c : floor.cells) known += c != Cell::kUnknown;
  std::printf(
      "20 x 20 m floor at 0.05 m from %d views (voxel 0.06 m): tree %.1f MB (%zu leaves), floor "
      "grid %d x %d with %.0f m^2 known (%.0f m^2 traversable); %.1f ms per view; projection "
      "%.1f ms, inflation %.1f ms (the navigator does both after each map update)\n",
      views, map.MemoryBytes() / 1048576.0, map.Leaves(), floor.geometry.width,
      floor.geometry.height, known * 0.0025,
      std::count(free.free.begin(), free.free.end(), 1) * 0.0025, insert_ms / views, project_ms,
      inflate_ms);
  return 0;
}

// ---- bench follow -------------------------------------------------------------------------

float BoxDistance(const SimBox& b, const Eigen::Vector2f& p) {
  const float dx = std::max({b.min.x() - p.x(), 0.0f, p.x() - b.max.x()});
  const float dy = std::max({b.min.y() - p.y(), 0.0f, p.y() - b.max.y()});
  return std::hypot(dx, dy);
}

struct FollowTrial {
  double in_view = 0, median_distance = 0;
  int collisions = 0, losses = 0, reacquired = 0, search_frames = 0;
  std::string first_collision;  // what was hit, when
  std::string error;
};

/// Tallies a closed-loop trial frame by frame: the target in view, the distance kept, contacts
/// with boxes and people (who moved), losses, re-acquisitions and frames spent searching.
class FollowTally final : public RunSink {
 public:
  FollowTally(const Simulator& sim, const NavigationConfig& nav, FollowTrial* out)
      : sim_(sim), nav_(nav), out_(*out) {}
  bool Add(const RunFrame& f, std::string*) override {
    const NavigationStep& step = *f.navigation;
    const std::vector<GroundTruth>& truth = *f.truth;
    const TrackingResult& r = *f.result;
    const GroundTruth& target = truth[0];
    const Eigen::Vector2f robot = sim_.T_world_base().translation().head<2>();
    ++frames_;
    seen_ += target.has_box && target.visible_fraction >= 0.25f;
    distance_.push_back((target.position - robot).norm());
    std::string with;
    for (std::size_t b = 0; b < sim_.scenario().boxes.size(); ++b) {
      const SimBox& box = sim_.scenario().boxes[b];
      if (box.min.z() < nav_.map.robot_height_m &&
          BoxDistance(box, robot) < nav_.traversability.robot_radius_m)
        with = "box " + std::to_string(b);
    }
    for (const GroundTruth& g : truth)  // a person's body: 0.2 m around their floor position
      if ((g.position - robot).norm() < nav_.traversability.robot_radius_m + 0.2f)
        with = "person " + std::to_string(g.id);
    const bool hit = !with.empty();
    if (hit && !colliding_) {  // count contacts, not frames in contact
      ++out_.collisions;
      // Who moved: the simulated people do not avoid the robot.
      char how[64];
      std::snprintf(how, sizeof(how), " (robot %s at %.2f m/s)",
                    step.command.v > 0.05f    ? "driving"
                    : step.command.v < -0.05f ? "backing away"
                                              : "standing",
                    std::abs(step.command.v));
      out_.first_collision += (out_.first_collision.empty() ? "" : ", ") + with +
                              " at t=" + std::to_string(int(truth[0].t)) + " s" + how;
    }
    colliding_ = hit;
    out_.search_frames += step.command.mode == DriveMode::kSearch;
    if (r.tracks.target_lost && !was_lost_) ++out_.losses;
    if (!r.tracks.target_lost && was_lost_) ++out_.reacquired;
    was_lost_ = r.tracks.target_lost;
    return true;
  }
  bool Finish(const RunSummary&, std::string*) override {
    out_.in_view = frames_ ? double(seen_) / frames_ : 0;
    out_.median_distance = Median(distance_);
    return true;
  }

 private:
  const Simulator& sim_;
  const NavigationConfig& nav_;
  FollowTrial& out_;
  std::vector<double> distance_;
  int frames_ = 0, seen_ = 0;
  bool was_lost_ = false, colliding_ = false;
};

FollowTrial RunClosedLoop(const std::string& scenario, std::uint32_t seed,
                          const NavigationConfig& nav) {
  FollowTrial out;
  SimOptions o;
  o.seed = seed;
  auto sim = Simulator::Create(scenario, o, &out.error);
  if (!sim) return out;
  SimulatorSource source(std::move(sim));
  auto tracking = PeopleTracking::Create(TrackingConfig{}, &out.error);
  auto navigator = Navigator::Create(nav, &out.error);
  if (!tracking || !navigator) return out;
  FollowTally tally(source.simulator(), nav, &out);
  RunTracking(source, *tracking, navigator.get(), {&tally});
  return out;
}

struct FollowArgs {
  int trials = 10;
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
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
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < work.size();) {
      const auto t0 = Clock::now();
      results[i] = RunClosedLoop(work[i].first, std::uint32_t(work[i].second), a.nav);
      seconds[i] = MsSince(t0) / 1000;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, a.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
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
    if (scenario == "follow")
      follow_ok += f.in_view >= 0.95 && f.collisions == 0 &&
                   std::abs(f.median_distance - a.nav.control.follow_distance_m) <= 0.2;
    else
      loss_ok += f.losses > 0 && f.reacquired >= f.losses, loss_contacts += f.collisions;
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
