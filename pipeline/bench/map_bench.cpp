#include "pipeline/bench/map_bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "filters/voxel_grid.hpp"
#include "mapping/navigation.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/people_detector.hpp"
#include "pipeline/sim/sim_render.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/stats.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {
namespace {

using Clock = std::chrono::steady_clock;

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

}  // namespace

bool FilteredWorldPoints(const Frame& frame, float leaf_m, std::vector<Eigen::Vector3f>* points,
                         Eigen::Isometry3f* T_world_camera, std::string* error) {
  PipelineConfig c;
  c.DeriveFromVoxel(leaf_m);
  auto det = PeopleDetector::Create(c, error);
  if (!det) return false;
  const DetectionResult r = det->Detect(frame);
  if (!r.ok) {
    *error = r.error;
    return false;
  }
  const Eigen::Isometry3f W = frame.T_world_camera ? *frame.T_world_camera : FloorFrame(r.ground);
  *T_world_camera = W;
  points->clear();
  for (const auto& p : *r.filtered) points->push_back(W * p.getVector3fMap());
  return true;
}

InsertionFigures MeasureInsertion(const std::vector<Eigen::Vector3f>& points,
                                  const Eigen::Vector3f& origin, int repeats) {
  InsertionFigures f;
  Grid2D floor[2];
  for (int mode = 0; mode < 2; ++mode) {
    std::vector<double> ms;
    for (int k = 0; k < repeats; ++k) {
      OccupancyConfig oc;
      oc.discretize = mode == 1;
      OccupancyMap map(oc);
      const auto t0 = Clock::now();
      map.Insert(points, origin);
      ms.push_back(MsSince(t0));
      f.tree_bytes = map.MemoryBytes();
      if (k == 0) floor[mode] = map.Project({-6, -6}, {6, 6});
    }
    f.ms[mode] = Median(ms);
  }
  int same = 0;
  for (std::size_t i = 0; i < floor[0].cells.size(); ++i)
    same += floor[0].cells[i] == floor[1].cells[i];
  f.floor_cells_equal = floor[0].cells.empty() ? 0 : double(same) / double(floor[0].cells.size());
  return f;
}

double MeasureBfs(int repeats, Plan* plan) {
  BoolGrid g;
  g.geometry.width = g.geometry.height = 1000;
  g.free.resize(1000000);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  for (auto& f : g.free) f = u(rng) > 0.2f;
  g.free[0] = g.free[999999] = 1;
  std::vector<double> ms;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = Clock::now();
    *plan = PlanBfsCells(g, {0, 0}, {999, 999});
    ms.push_back(MsSince(t0));
  }
  return Median(ms);
}

FloorMapFigures MeasureFloorMap() {
  FloorMapFigures m;
  OccupancyMap map(OccupancyConfig{});
  const SimWorld world = Floor20();
  SimRenderer renderer;
  SensorModel sensor;
  VoxelGrid voxel(VoxelGridConfig{});
  double insert_ms = 0;
  for (float x = 2.0f; x < 20.0f; x += 4.0f)
    for (float y = 2.0f; y < 20.0f; y += 4.0f)
      for (int v = 0; v < 8; ++v) {
        Eigen::Isometry3f base = Eigen::Translation3f(x, y, 0) *
                                 Eigen::AngleAxisf(v * float(M_PI) / 4, Eigen::Vector3f::UnitZ());
        const Eigen::Isometry3f Tc = CameraOnBase(base, 1.0f, 0.0f);
        const SimRender r = renderer.Render(world, sensor, Tc, std::uint64_t(++m.views));
        std::vector<Eigen::Vector3f> pts;  // as the pipeline hands them over: voxel-filtered
        for (const auto& q : voxel.Filter(r.cloud).cloud) pts.push_back(Tc * q.getVector3fMap());
        const auto t0 = Clock::now();
        map.Insert(pts, Tc.translation());
        insert_ms += MsSince(t0);
      }
  const auto tp = Clock::now();
  const Grid2D floor = map.Project();
  m.project_ms = MsSince(tp);
  const auto ti = Clock::now();
  const BoolGrid free = Traversable(floor, TraversabilityConfig{});
  m.inflate_ms = MsSince(ti);
  int known = 0;
  for (Cell c : floor.cells) known += c != Cell::kUnknown;
  m.tree_mb = map.MemoryBytes() / 1048576.0;
  m.leaves = map.Leaves();
  m.width = floor.geometry.width;
  m.height = floor.geometry.height;
  m.known_m2 = known * 0.0025;
  m.free_m2 = double(std::count(free.free.begin(), free.free.end(), 1)) * 0.0025;
  m.insert_ms_per_view = insert_ms / m.views;

  // One view more (the middle spot's first view, again), spread as track --map inserts it,
  // beside OctoMap's insertion of it into a copy of the map (its .bt).
  {
    const Eigen::Isometry3f base =
        Eigen::Translation3f(10.0f, 10.0f, 0) * Eigen::AngleAxisf(0.0f, Eigen::Vector3f::UnitZ());
    const Eigen::Isometry3f Tc = CameraOnBase(base, 1.0f, 0.0f);
    const SimRender r = renderer.Render(world, sensor, Tc, std::uint64_t(m.views + 1));
    std::vector<Eigen::Vector3f> pts;
    for (const auto& q : voxel.Filter(r.cloud).cloud) pts.push_back(Tc * q.getVector3fMap());
    std::string error;
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("pptrack-bench-map-" + std::to_string(::getpid()) + ".bt"))
                                 .string();
    std::unique_ptr<OccupancyMap> copy;
    if (map.Save(path, &error)) copy = OccupancyMap::Load(path, OccupancyConfig{}, &error);
    std::filesystem::remove(path);
    auto t0 = Clock::now();
    map.BeginInsert(pts, Tc.translation(), {}, NavigationConfig{}.spread_steps());
    map.Finish();
    m.spread_ms = MsSince(t0);
    if (copy) {
      t0 = Clock::now();
      copy->Insert(pts, Tc.translation());
      m.octomap_ms = MsSince(t0);
    }
    t0 = Clock::now();
    const Grid2D again = map.Project();
    m.reproject_ms = MsSince(t0);
    t0 = Clock::now();
    const Grid2D all = map.ProjectAll();
    m.project_all_ms = MsSince(t0);
    m.same_grid = again.cells == all.cells && again.geometry.width == all.geometry.width &&
                  again.geometry.height == all.geometry.height &&
                  again.geometry.origin == all.geometry.origin;
  }
  return m;
}

}  // namespace pptrack
