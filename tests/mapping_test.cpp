// The map: BFS on handmade grids, and an OctoMap of a generated room seen by the simulated sensor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "mapping/bfs.hpp"
#include "mapping/controller.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/sim/sim_render.hpp"

namespace pptrack {
namespace {

BoolGrid Parse(const std::vector<std::string>& rows) {
  BoolGrid g;
  std::string error;
  EXPECT_TRUE(ParseBoolGrid(rows, 1.0f, &g, &error)) << error;
  return g;
}

TEST(Bfs, ShortestPathsOnHandmadeGrids) {
  // Open 5 × 5: corner to corner is 4 diagonal moves.
  const BoolGrid open = Parse({".....", ".....", ".....", ".....", "....."});
  Plan p = PlanBfsCells(open, {0, 0}, {4, 4});
  ASSERT_TRUE(p.reachable) << p.reason;
  EXPECT_EQ(p.steps, 4);
  EXPECT_NEAR(p.length_m, 4 * std::sqrt(2.0f), 1e-5f);
  EXPECT_EQ(p.cells.front(), Eigen::Vector2i(0, 0));
  EXPECT_EQ(p.cells.back(), Eigen::Vector2i(4, 4));

  // A wall with one gap: around through it. Rows are listed top (y = 4) first.
  const BoolGrid wall = Parse({"..#..",  //
                               "..#..",  //
                               "..#..",  //
                               "..#..",  //
                               "....."});
  p = PlanBfsCells(wall, {0, 4}, {4, 4});
  ASSERT_TRUE(p.reachable);
  // The gap (2,0) can only be entered from (1,0): the diagonal from (1,1) would cut the wall's
  // corner (2,1). (0,4) → (1,0) is 4 moves, through the gap to (3,0) 2, up to (4,4) 4: 10.
  EXPECT_EQ(p.steps, 10);
  for (std::size_t k = 1; k < p.cells.size(); ++k) {
    const Eigen::Vector2i a = p.cells[k - 1], b = p.cells[k];
    ASSERT_LE((b - a).cwiseAbs().maxCoeff(), 1);
    ASSERT_TRUE(wall.Free(b));
    if (a.x() != b.x() && a.y() != b.y()) {  // diagonal: no corner cut
      EXPECT_TRUE(wall.Free({a.x(), b.y()}) && wall.Free({b.x(), a.y()})) << k;
    }
  }

  // Two blocked corners touch diagonally: the diagonal between them is no passage.
  const BoolGrid corner = Parse({"#.", ".#"});
  p = PlanBfsCells(corner, {0, 0}, {1, 1});
  EXPECT_FALSE(p.reachable);
  EXPECT_NE(p.reason.find("unreachable"), std::string::npos) << p.reason;
}

/// Shortest move counts by repeated relaxation over the same moves: an independent check of BFS.
std::vector<int> Relaxed(const BoolGrid& g, const Eigen::Vector2i& from) {
  const int w = g.geometry.width, h = g.geometry.height, inf = 1 << 29;
  std::vector<int> d(std::size_t(w * h), inf);
  d[g.geometry.Index(from)] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector2i a(x, y), b(x + dx, y + dy);
            if ((dx || dy) && g.Free(b) && d[g.geometry.Index(a)] < inf &&
                (!dx || !dy || (g.Free({x + dx, y}) && g.Free({x, y + dy}))) &&
                d[g.geometry.Index(a)] + 1 < d[g.geometry.Index(b)]) {
              d[g.geometry.Index(b)] = d[g.geometry.Index(a)] + 1;
              changed = true;
            }
          }
  }
  return d;
}

TEST(Bfs, MoveCountsEqualAnIndependentRelaxationOnRandomGrids) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    BoolGrid g;
    g.geometry.width = 23;
    g.geometry.height = 17;
    g.geometry.resolution = 0.1f;
    g.free.resize(23 * 17);
    for (auto& f : g.free) f = std::uniform_real_distribution<float>(0, 1)(rng) > 0.3f;
    const Eigen::Vector2i from(0, 0);
    g.free[0] = 1;
    const std::vector<int> d = Relaxed(g, from);
    for (int y = 0; y < 17; ++y)
      for (int x = 0; x < 23; ++x) {
        const Plan p = PlanBfsCells(g, from, {x, y});
        const int want = d[g.geometry.Index({x, y})];
        if (want >= (1 << 29)) {
          EXPECT_FALSE(p.reachable) << trial << " " << x << "," << y;
        } else {
          ASSERT_TRUE(p.reachable) << trial << " " << x << "," << y << ": " << p.reason;
          EXPECT_EQ(p.steps, want) << trial << " " << x << "," << y;
        }
      }
  }
}

TEST(Bfs, ClearReasonsAndFirstReachableGoal) {
  const BoolGrid g = Parse({"...#.", "...#.", "...#."});
  Plan p = PlanBfsCells(g, {0, 0}, {9, 0});
  EXPECT_FALSE(p.reachable);
  EXPECT_NE(p.reason.find("outside"), std::string::npos) << p.reason;
  p = PlanBfsCells(g, {0, 0}, {3, 1});
  EXPECT_NE(p.reason.find("not traversable"), std::string::npos) << p.reason;
  p = PlanBfsCells(g, {0, 0}, {4, 1});
  EXPECT_NE(p.reason.find("unreachable"), std::string::npos) << p.reason;
  // Goals in order (world coordinates, 1 m cells): the first two cannot be reached.
  int index = -2;
  p = PlanFirstReachable(g, {0.5f, 0.5f}, {{4.5f, 0.5f}, {3.5f, 2.5f}, {2.5f, 2.5f}, {0.5f, 2.5f}},
                         &index);
  ASSERT_TRUE(p.reachable) << p.reason;
  EXPECT_EQ(index, 2);
  EXPECT_EQ(p.cells.back(), Eigen::Vector2i(2, 2));
  p = PlanFirstReachable(g, {0.5f, 0.5f}, {{4.5f, 0.5f}}, &index);
  EXPECT_FALSE(p.reachable);
  EXPECT_EQ(index, -1);
  BoolGrid bad;
  std::string error;
  EXPECT_FALSE(ParseBoolGrid({"..", "..."}, 1.0f, &bad, &error));
  EXPECT_NE(error.find("row 2"), std::string::npos) << error;
}

// A generated flat: room A x ∈ [0, 4]; beyond the wall x = 4 two small rooms split by y = 0:
// B2 (y > 0) through a 1.0 m doorway, B1 (y < 0) only through a 0.3 m gap.
std::vector<SimBox> Flat() {
  const Rgb c{200, 190, 170};
  const float t = 0.1f, h = 2.4f;
  return {
      {{-t, -2 - t, 0}, {6 + t, -2, h}, c},    // y = −2
      {{-t, 2, 0}, {6 + t, 2 + t, h}, c},      // y = +2
      {{-t, -2, 0}, {0, 2, h}, c},             // x = 0
      {{6, -2, 0}, {6 + t, 2, h}, c},          // x = 6
      {{4, -2, 0}, {4 + t, -1.2f, h}, c},      // x = 4, below the gap
      {{4, -0.9f, 0}, {4 + t, 0.5f, h}, c},    // between the gap and the doorway
      {{4, 1.5f, 0}, {4 + t, 2, h}, c},        // above the doorway
      {{4 + t, -t / 2, 0}, {6, t / 2, h}, c},  // y = 0 between B1 and B2
  };
}

/// The sensor (1 m high, level) turns on the spot at `spots`, 8 views each, into `map`: each view
/// at once, or spread over `steps` calls of Continue() when steps > 0. The views are 320×240 with
/// the Kinect's field of view (as the simulator's `size=320x240`): at 5 m a pixel is 1.9 cm, under
/// half a 5 cm voxel, and a view has a quarter of a 640×480 one's pixels to render.
void Scan(OccupancyMap* map, const SimWorld& world, const std::vector<Eigen::Vector2f>& spots,
          const std::vector<Eigen::Vector2f>& people_to_leave_out, int steps = 0) {
  SensorModel sensor;
  sensor.intrinsics = {262.5f, 262.5f, 159.5f, 119.5f, 320, 240};
  SimRenderer renderer;
  int k = 0;
  for (const Eigen::Vector2f& s : spots) {
    for (int view = 0; view < 8; ++view) {
      Eigen::Isometry3f base = Eigen::Isometry3f::Identity();
      base.translation() << s.x(), s.y(), 0.0f;
      base.linear() = Eigen::AngleAxisf(float(view) * float(M_PI) / 4, Eigen::Vector3f::UnitZ())
                          .toRotationMatrix();
      const Eigen::Isometry3f T = CameraOnBase(base, 1.0f, 0.25f);
      const SimRender r = renderer.Render(world, sensor, T, std::uint64_t(++k));
      std::vector<Eigen::Vector3f> pts;
      for (const auto& p : r.cloud) {
        if (std::isfinite(p.z)) pts.push_back(T * p.getVector3fMap());
      }
      if (steps == 0) {
        map->Insert(pts, T.translation(), people_to_leave_out);
        continue;
      }
      map->BeginInsert(pts, T.translation(), people_to_leave_out, steps);
      int calls = 0;
      while (map->Continue()) ++calls;
      EXPECT_EQ(calls + 1, steps) << "one call per step";
    }
  }
}

class RoomMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimWorld world;
    world.boxes = Flat();
    SimPerson someone;
    someone.position = {2.0f, -1.2f};
    world.people.push_back(someone);
    const std::vector<Eigen::Vector2f> spots = {
        {1.0f, 0.0f}, {3.0f, 0.5f}, {5.0f, 1.0f}, {5.0f, -1.0f}};
    with_person_ = new OccupancyMap(OccupancyConfig{});
    Scan(with_person_, world, spots, {});
    map_ = new OccupancyMap(OccupancyConfig{});
    Scan(map_, world, spots, {someone.position});
  }
  static void TearDownTestSuite() {
    delete map_;
    delete with_person_;
  }
  static OccupancyMap* map_;          // the person left out
  static OccupancyMap* with_person_;  // the person inserted like anything else
};
OccupancyMap* RoomMap::map_ = nullptr;
OccupancyMap* RoomMap::with_person_ = nullptr;

TEST_F(RoomMap, RaysClearFreeSpaceWallsAreOccupiedTheOutsideUnknown) {
  EXPECT_EQ(map_->Query({2.0f, 0.0f, 0.6f}), Cell::kFree);
  EXPECT_EQ(map_->Query({5.0f, 1.0f, 1.5f}), Cell::kFree);
  EXPECT_EQ(map_->Query({3.97f, -1.6f, 0.8f}), Cell::kOccupied);  // the x = 4 wall's face
  EXPECT_EQ(map_->Query({-0.6f, 0.0f, 0.8f}), Cell::kUnknown);    // behind the wall x = 0

  const Grid2D grid = map_->Project();
  int occupied = 0, free = 0;
  for (Cell c : grid.cells) occupied += c == Cell::kOccupied, free += c == Cell::kFree;
  // Room A and B are 6 × 4 m = 9600 cells of 5 cm; walls a few hundred.
  EXPECT_GT(free, 7000);
  EXPECT_GT(occupied, 500);
  EXPECT_EQ(grid.at(grid.geometry.CellOf({2.0f, 0.0f})), Cell::kFree);
  EXPECT_EQ(grid.at(grid.geometry.CellOf({3.98f, -1.6f})), Cell::kOccupied);
}

TEST_F(RoomMap, TheDoorwayIsPassableTheNarrowGapIsNot) {
  TraversabilityConfig robot;  // r = 0.25 m, no clearance: the gap test is about the robot itself
  robot.clearance_m = 0.0f;
  const BoolGrid grid = Traversable(map_->Project(), robot);
  const Plan to_b2 = PlanBfs(grid, {1.0f, 0.0f}, {5.0f, 1.0f});
  ASSERT_TRUE(to_b2.reachable) << to_b2.reason;
  bool through_door = false;
  for (const auto& p : to_b2.points)
    through_door |= std::abs(p.x() - 4.05f) < 0.06f && p.y() > 0.5f && p.y() < 1.5f;
  EXPECT_TRUE(through_door);
  // Straight-line lower bound 4.12 m; the path detours through the door, by BFS steps.
  EXPECT_GT(to_b2.length_m, 4.1f);
  EXPECT_LT(to_b2.length_m, 6.0f);
  const Plan to_b1 = PlanBfs(grid, {1.0f, 0.0f}, {5.0f, -1.0f});
  EXPECT_FALSE(to_b1.reachable) << "a 0.3 m gap is no way for a robot of radius 0.25 m";
  // A thin robot fits through the gap (the wall ends blur by a voxel: 0.2 m of it is free).
  TraversabilityConfig thin;
  thin.robot_radius_m = 0.05f;
  thin.clearance_m = 0.0f;
  EXPECT_TRUE(PlanBfs(Traversable(map_->Project(), thin), {1.0f, 0.0f}, {5.0f, -1.0f}).reachable);
}

TEST_F(RoomMap, PeopleDoNotBecomeWalls) {
  const Grid2D with = with_person_->Project(), without = map_->Project();
  const Eigen::Vector2i at = without.geometry.CellOf({2.0f, -1.2f});
  int with_occ = 0, without_occ = 0;
  for (int dy = -6; dy <= 6; ++dy)
    for (int dx = -6; dx <= 6; ++dx) {
      with_occ +=
          with.at(with.geometry.CellOf({2.0f + 0.05f * dx, -1.2f + 0.05f * dy})) == Cell::kOccupied;
      without_occ += without.at(at + Eigen::Vector2i(dx, dy)) == Cell::kOccupied;
    }
  EXPECT_GT(with_occ, 10) << "inserted like anything else, the person is an obstacle";
  EXPECT_EQ(without_occ, 0);
}

std::string Bytes(const OccupancyMap& map, const std::string& name) {
  const std::string path = testing::TempDir() + "/" + name;
  std::string error;
  EXPECT_TRUE(map.Save(path, &error)) << error;
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(SpreadInsertion, OverFramesGivesTheSameMap) {
  SimWorld world;
  world.boxes = Flat();
  SimPerson someone;
  someone.position = {2.0f, -1.2f};
  world.people.push_back(someone);
  const std::vector<Eigen::Vector2f> spots = {{3.0f, 0.5f}};  // 8 views through both rooms
  OccupancyMap at_once{OccupancyConfig{}};
  Scan(&at_once, world, spots, {someone.position});
  for (int steps : {1, 4, 5}) {  // 4: what track --map gives it
    OccupancyMap spread{OccupancyConfig{}};
    Scan(&spread, world, spots, {someone.position}, steps);
    EXPECT_FALSE(spread.pending());
    EXPECT_EQ(spread.Leaves(), at_once.Leaves()) << steps << " steps";
    EXPECT_TRUE(Bytes(spread, "spread.bt") == Bytes(at_once, "at_once.bt")) << steps << " steps";
  }
  // Half-way, the map holds part of the scan; Finish completes it; Insert finishes a pending one.
  OccupancyMap half{OccupancyConfig{}};
  Scan(&half, world, {{1.0f, 0.0f}}, {}, 0);
  const std::size_t before = half.Leaves();
  std::vector<Eigen::Vector3f> wall;
  for (float y = -1.5f; y <= 1.5f; y += 0.05f)
    for (float z = 0.1f; z <= 1.0f; z += 0.05f) wall.push_back({3.99f, y, z});
  half.BeginInsert(wall, {1.0f, 0.0f, 1.0f}, {}, 4);
  EXPECT_TRUE(half.pending());
  EXPECT_TRUE(half.Continue());
  EXPECT_EQ(half.Leaves(), before) << "rays cast, no cell updated yet";
  half.Insert(wall, {1.0f, 0.0f, 1.0f});
  EXPECT_FALSE(half.pending());
  EXPECT_EQ(half.Query({3.99f, 0.0f, 0.5f}), Cell::kOccupied);
}

void ExpectSameGrid(const Grid2D& a, const Grid2D& b, const std::string& what) {
  EXPECT_EQ(a.geometry.width, b.geometry.width) << what;
  EXPECT_EQ(a.geometry.height, b.geometry.height) << what;
  EXPECT_EQ(a.geometry.origin, b.geometry.origin) << what;
  int differ = 0;
  for (std::size_t i = 0; i < std::min(a.cells.size(), b.cells.size()); ++i)
    differ += a.cells[i] != b.cells[i];
  EXPECT_EQ(differ, 0) << what << ": cells of the grid projected again that differ";
}

// The floor grid after spread insertions, projected again only where they changed it, is the
// grid of every leaf: as the robot goes from room to room (the map grows) and after an
// insertion at once (all of it projected again).
TEST(FloorGrid, ProjectedWhereTheMapChangedIsTheWholeProjection) {
  SimWorld world;
  world.boxes = Flat();
  OccupancyMap map{OccupancyConfig{}};
  int k = 0;
  for (const Eigen::Vector2f& spot :
       {Eigen::Vector2f(1.0f, 0.0f), Eigen::Vector2f(3.0f, 0.5f), Eigen::Vector2f(5.0f, -1.0f)}) {
    Scan(&map, world, {spot}, {}, 5);
    const Grid2D grid = map.Project();
    ExpectSameGrid(grid, map.ProjectAll(), "spot " + std::to_string(++k));
    int known = 0;
    for (Cell c : grid.cells) known += c != Cell::kUnknown;
    EXPECT_GT(known, 1000 * k) << "the map grows";
  }
  Scan(&map, world, {{1.0f, 0.0f}}, {});
  ExpectSameGrid(map.Project(), map.ProjectAll(), "after Insert");
}

// A robot driving out of the map: after each spot's spread insertions the bounds, found again
// from the leaves at the old bounds' edges only, are OctoMap's own to the last bit (those of the
// same scans inserted whole, where they come from every leaf), and so is the grid.
TEST(FloorGrid, BoundsFoundAtTheEdgesAreOctoMapsAsTheMapGrows) {
  SimWorld world;
  world.boxes = Flat();
  OccupancyMap map{OccupancyConfig{}}, whole{OccupancyConfig{}};
  double first = 0, grew = 0;
  int k = 0;
  for (const Eigen::Vector2f& spot : {Eigen::Vector2f(1.0f, 0.0f), Eigen::Vector2f(2.5f, 0.8f),
                                      Eigen::Vector2f(3.5f, -1.2f), Eigen::Vector2f(0.2f, 1.5f)}) {
    const std::string what = "spot " + std::to_string(++k);
    Scan(&map, world, {spot}, {}, 4);
    Scan(&whole, world, {spot}, {});
    double lo[2], hi[2], lo_all[2], hi_all[2];
    map.Bounds(lo, hi);
    whole.Bounds(lo_all, hi_all);
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(lo[a], lo_all[a]) << what << ", axis " << a;
      EXPECT_EQ(hi[a], hi_all[a]) << what << ", axis " << a;
    }
    const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    if (k == 1) first = area;
    grew = std::max(grew, area / first);
    ExpectSameGrid(map.Project(), map.ProjectAll(), what);
  }
  EXPECT_GT(grew, 1.04) << "the map grew, so its bounds were found again";
}

// Scans into a map that already holds them: the same views again and again (cells clamp, so
// OctoMap's early abort skips them), with a person who moves (cells occupied, then free):
// pptrack's spread insertion, a node at a time, makes OctoMap's map bit for bit.
TEST(SpreadInsertion, RepeatedScansWithAMovingPersonGiveOctoMapsMap) {
  SimWorld world;
  world.boxes = Flat();
  world.people.emplace_back();
  OccupancyMap octomap_map{OccupancyConfig{}}, spread{OccupancyConfig{}};
  std::string first;
  for (int round = 0; round < 3; ++round) {
    world.people[0].position = {1.8f + 0.5f * float(round), -1.0f + 0.3f * float(round)};
    Scan(&octomap_map, world, {{1.0f, 0.0f}}, {});
    Scan(&spread, world, {{1.0f, 0.0f}}, {}, round == 1 ? 2 : 5);
    EXPECT_EQ(spread.Leaves(), octomap_map.Leaves()) << "round " << round;
    ExpectSameGrid(spread.Project(), spread.ProjectAll(), "round " + std::to_string(round));
    const std::string bytes = Bytes(spread, "spread.bt");
    EXPECT_TRUE(bytes == Bytes(octomap_map, "octomap.bt")) << "round " << round;
    if (round == 0) first = bytes;
  }
  EXPECT_NE(Bytes(spread, "spread.bt"), first) << "the later rounds changed the map";
}

TEST_F(RoomMap, SavesAndLoadsABtFileAndNamesBadFiles) {
  const std::string path = testing::TempDir() + "/room.bt";
  std::string error;
  ASSERT_TRUE(map_->Save(path, &error)) << error;
  auto back = OccupancyMap::Load(path, OccupancyConfig{}, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->Leaves(), map_->Leaves());
  const Grid2D a = map_->Project({-0.5f, -2.5f}, {6.5f, 2.5f});
  const Grid2D b = back->Project({-0.5f, -2.5f}, {6.5f, 2.5f});
  int differ = 0;
  for (std::size_t i = 0; i < a.cells.size(); ++i) differ += a.cells[i] != b.cells[i];
  EXPECT_EQ(differ, 0);

  EXPECT_FALSE(OccupancyMap::Load(testing::TempDir() + "/none.bt", OccupancyConfig{}, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  const std::string junk = testing::TempDir() + "/junk.bt";
  std::ofstream(junk) << "hello\n";
  EXPECT_FALSE(OccupancyMap::Load(junk, OccupancyConfig{}, &error));
  EXPECT_NE(error.find("not an OctoMap"), std::string::npos) << error;
  // Truncated: the header and half the data.
  std::ifstream in(path, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = testing::TempDir() + "/cut.bt";
  std::ofstream(cut, std::ios::binary) << all.substr(0, all.size() / 2);
  EXPECT_FALSE(OccupancyMap::Load(cut, OccupancyConfig{}, &error));
  EXPECT_NE(error.find("corrupt or truncated"), std::string::npos) << error;
}

/// Unicycle integration of a command over dt.
void Move(BasePose* p, const Command& c, float dt) {
  p->position += dt * c.v * Eigen::Vector2f(std::cos(p->yaw), std::sin(p->yaw));
  p->yaw += dt * c.w;
}

TEST(Controller, FollowsAStandingTargetToTheFollowDistanceWithinTheLimits) {
  ControlConfig cfg;
  cfg.follow_distance_m = 0.8f;  // the paper's distance: 2.55 m to close
  Controller ctl(cfg);
  BasePose robot;  // at the origin facing +x; the target ahead-left
  const Eigen::Vector2f target(3.0f, 1.5f);
  const float dt = 1.0f / 30;
  Command prev;
  for (int k = 0; k < 600; ++k) {
    const Command c = ctl.Follow(k * dt, robot, target);
    EXPECT_LE(std::abs(c.v), cfg.v_max + 1e-6f);
    EXPECT_LE(std::abs(c.w), cfg.w_max + 1e-6f);
    // Speeding up within a_max, slowing down within 2 a_max.
    const float a = std::abs(c.v) < std::abs(prev.v) ? 2 * cfg.a_max : cfg.a_max;
    EXPECT_LE(std::abs(c.v - prev.v), a * dt + 1e-5f) << k;
    EXPECT_LE(std::abs(c.w - prev.w), cfg.dw_max * dt + 1e-5f) << k;
    EXPECT_EQ(c.mode, DriveMode::kFollow);
    Move(&robot, c, dt);
    prev = c;
  }
  EXPECT_NEAR((target - robot.position).norm(), cfg.follow_distance_m, 0.15f);
  const Eigen::Vector2f d = target - robot.position;
  EXPECT_NEAR(std::remainder(std::atan2(d.y(), d.x()) - robot.yaw, 2 * M_PI), 0.0, 0.12);
  EXPECT_NEAR(FollowGoal(target, {0, 0}, 0.8f).norm(), target.norm() - 0.8f, 1e-5f);
}

TEST(Controller, ATurnChangesOnlyAfterAlphaAgreeingFrames) {
  ControlConfig cfg;
  cfg.action_frames = 4;
  Controller ctl(cfg);
  const BasePose robot;
  const Eigen::Vector2f left(2.0f, 1.0f), right(2.0f, -1.0f);
  // Left for 3 frames: below α, no turn yet.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(ctl.Follow(k / 30.0, robot, left).w, 0.0f) << k;
  EXPECT_GT(ctl.Follow(3 / 30.0, robot, left).w, 0.0f) << "the 4th agreeing frame turns";
  // One frame judging "right" (a glitch) does not reverse the turn; the set-point is dropped.
  const Command glitch = ctl.Follow(4 / 30.0, robot, right);
  EXPECT_GE(glitch.w, 0.0f);
  float w = 0;
  for (int k = 5; k < 5 + 4 + 10; ++k) w = ctl.Follow(k / 30.0, robot, right).w;
  EXPECT_LT(w, 0.0f) << "four agreeing frames later it turns right";
}

TEST(Controller, DrivesAPlannedPathToItsEndAndStops) {
  const BoolGrid g = Parse({"..........", "..........", "######....", "..........",
                            ".........."});  // 1 m cells, a wall to go around
  const Plan plan = PlanBfs(g, {0.5f, 0.5f}, {0.5f, 4.5f});
  ASSERT_TRUE(plan.reachable) << plan.reason;
  ControlConfig cfg;
  cfg.v_max = 1.0f;
  Controller ctl(cfg);
  BasePose robot;
  robot.position = {0.5f, 0.5f};
  const float dt = 1.0f / 30;
  Command c;
  c.mode = DriveMode::kGoto;
  float closest_to_wall = 1e9f;
  for (int k = 0; k < 1800 && c.mode != DriveMode::kStop; ++k) {
    c = ctl.Drive(k * dt, robot, plan, DriveMode::kGoto, "test");
    Move(&robot, c, dt);
    if (robot.position.x() < 6.0f)  // the wall occupies y in [2, 3) for x < 6
      closest_to_wall = std::min(closest_to_wall, std::min(std::abs(robot.position.y() - 2.0f),
                                                           std::abs(robot.position.y() - 3.0f)));
    EXPECT_FALSE(robot.position.x() < 6.0f && robot.position.y() > 2.0f &&
                 robot.position.y() < 3.0f)
        << "drove through the wall at " << robot.position.transpose();
  }
  EXPECT_EQ(c.mode, DriveMode::kStop);
  EXPECT_GT(closest_to_wall, 0.2f) << "kept to the path, clear of the wall";
  EXPECT_NE(c.reason.find("reached"), std::string::npos) << c.reason;
  EXPECT_LT((robot.position - Eigen::Vector2f(0.5f, 4.5f)).norm(), cfg.goal_reached_m + 0.05f);
  const Plan none = PlanBfs(g, {0.5f, 0.5f}, {2.5f, 2.5f});
  EXPECT_EQ(ctl.Drive(100.0, robot, none, DriveMode::kGoto, "x").mode, DriveMode::kStop);
}

}  // namespace
}  // namespace pptrack
