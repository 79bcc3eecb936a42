#include "mapping/occupancy.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>

#include "filters/validate.hpp"

namespace pptrack {

bool OccupancyConfig::IsValid(std::string* error) const {
  if (!(resolution_m >= 0.01f && resolution_m <= 1.0f))
    return Violation(error, "0.01 <= map resolution_m <= 1");
  if (!(max_range_m > 0)) return Violation(error, "map max_range_m > 0");
  if (!(floor_margin_m >= 0 && robot_height_m > floor_margin_m))
    return Violation(error, "0 <= map floor_margin_m < robot_height_m");
  if (!(person_radius_m >= 0)) return Violation(error, "map person_radius_m >= 0");
  return true;
}

/// A scan being inserted a part at a time: its rays, then its cell updates.
struct OccupancyMap::PendingScan {
  octomap::Pointcloud scan;
  octomap::point3d origin;
  std::size_t next_ray = 0, rays_per_step = 0;
  // The cells the rays cast so far reach, each once, in the order first reached: free along the
  // rays, occupied at their ends (disjoint once all are cast). A cell is known to be in a list
  // by its mark (VoxelMarks) or, without marks, by a set.
  std::vector<octomap::OcTreeKey> free, occupied;
  octomap::KeySet free_set, occupied_set;
  bool marked = false;  // the marks are used (else the sets)
  bool cast = false;    // every ray is cast; the updates are being applied
  std::size_t next_free = 0, next_occupied = 0;
  std::size_t updates_per_step = 0;
  int update_steps = 1;  // calls that apply the updates
};

/// Two bits per cell of a cube of cells around a scan's origin, reaching further than its rays:
/// whether a cell is in the scan's free list, and in its occupied one. Deciding that a cell
/// is new costs a byte read instead of the hash set's search (and a node allocation for each new
/// one); only the cells marked are cleared after a scan.
struct OccupancyMap::VoxelMarks {
  static constexpr std::uint8_t kFree = 1, kOccupied = 2;
  std::vector<std::uint8_t> bytes;
  int side = 0;
  octomap::OcTreeKey corner;  // the cube's lowest key

  // A cube for rays up to `reach` cells long from `origin`; false when it would be too large.
  bool Reset(const octomap::OcTreeKey& origin, int reach) {
    const long long n = 2LL * reach + 3;
    if (reach < 0 || n * n * n > (1LL << 26)) return false;  // 64 MB at most
    side = int(n);
    for (int i = 0; i < 3; ++i) corner[i] = octomap::key_type(origin[i] - (reach + 1));
    if (bytes.size() < std::size_t(n * n * n)) bytes.assign(std::size_t(n * n * n), 0);
    return true;
  }
  std::uint8_t* At(const octomap::OcTreeKey& k) {
    const int x = int(octomap::key_type(k[0] - corner[0])),
              y = int(octomap::key_type(k[1] - corner[1])),
              z = int(octomap::key_type(k[2] - corner[2]));
    if (x >= side || y >= side || z >= side) return nullptr;
    return &bytes[(std::size_t(x) * side + y) * side + z];
  }
};

OccupancyMap::OccupancyMap(const OccupancyConfig& config)
    : config_(config),
      tree_(std::make_unique<octomap::OcTree>(config.resolution_m)),
      marks_(std::make_unique<VoxelMarks>()) {}

OccupancyMap::~OccupancyMap() = default;

namespace {

octomap::Pointcloud WithoutPeople(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<Eigen::Vector2f>& people, float radius) {
  octomap::Pointcloud scan;
  scan.reserve(points.size());
  const float r2 = radius * radius;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    bool person = false;
    for (const Eigen::Vector2f& q : people)
      if ((p.head<2>() - q).squaredNorm() < r2) {
        person = true;
        break;
      }
    if (!person) scan.push_back(p.x(), p.y(), p.z());
  }
  return scan;
}

}  // namespace

void OccupancyMap::Insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& sensor,
                          const std::vector<Eigen::Vector2f>& people) {
  Finish();
  const octomap::Pointcloud scan = WithoutPeople(points, people, config_.person_radius_m);
  tree_->insertPointCloud(scan, octomap::point3d(sensor.x(), sensor.y(), sensor.z()),
                          config_.max_range_m, /*lazy_eval=*/false, config_.discretize);
}

void OccupancyMap::BeginInsert(const std::vector<Eigen::Vector3f>& points,
                               const Eigen::Vector3f& sensor,
                               const std::vector<Eigen::Vector2f>& people, int steps) {
  Finish();
  pending_ = std::make_unique<PendingScan>();
  PendingScan& s = *pending_;
  s.scan = WithoutPeople(points, people, config_.person_radius_m);
  s.origin = octomap::point3d(sensor.x(), sensor.y(), sensor.z());
  // About a third of the time goes to casting the rays and two thirds to updating the cells
  // (docs/BENCHMARKS.md), so the rays get 35 % of the steps.
  steps = std::max(1, steps);
  const int ray_steps = steps == 1 ? 1 : std::clamp((steps * 35 + 50) / 100, 1, steps - 1);
  s.update_steps = steps - ray_steps;  // 0: the updates follow the rays in the same call
  s.rays_per_step = std::max<std::size_t>(1, (s.scan.size() + ray_steps - 1) / ray_steps);
  octomap::OcTreeKey origin;
  s.marked = !config_.discretize && tree_->coordToKeyChecked(s.origin, origin) &&
             marks_->Reset(origin, int(std::ceil(config_.max_range_m / config_.resolution_m)) + 1);
}

namespace {

// Appends `key` to `list` unless it is in it (by its mark, or else by `set`).
void AddOnce(const octomap::OcTreeKey& key, std::uint8_t* mark, std::uint8_t bit,
             octomap::KeySet* set, std::vector<octomap::OcTreeKey>* list) {
  if (mark) {
    if (*mark & bit) return;
    *mark |= bit;
  } else if (!set->insert(key).second) {
    return;
  }
  list->push_back(key);
}

}  // namespace

bool OccupancyMap::Continue() {
  if (!pending_) return false;
  PendingScan& s = *pending_;
  if (!s.cast) {
    // A part of the rays. Without discretize this is OctoMap's computeUpdate (no bounding box)
    // ray by ray into the scan's sets — free cells along each ray, its end cell occupied when it
    // is within range, else the ray cut at max range and free only — with its last step, the
    // free cells that are also occupied dropped, done once at the end over the (few) occupied
    // cells instead of over all free cells after every part. With discretize: OctoMap's
    // computeDiscreteUpdate on each part; the same sets once united.
    const std::size_t end = std::min(s.scan.size(), s.next_ray + s.rays_per_step);
    const double max_range = config_.max_range_m;
    if (config_.discretize) {
      octomap::Pointcloud part;
      part.reserve(end - s.next_ray);
      for (std::size_t i = s.next_ray; i < end; ++i) part.push_back(s.scan[i]);
      tree_->computeDiscreteUpdate(part, s.origin, s.free_set, s.occupied_set, max_range);
    } else {
      octomap::KeyRay ray;
      VoxelMarks* marks = s.marked ? marks_.get() : nullptr;
      auto add = [&](const octomap::OcTreeKey& key, std::uint8_t bit, octomap::KeySet* set,
                     std::vector<octomap::OcTreeKey>* list) {
        std::uint8_t* mark = marks ? marks->At(key) : nullptr;
        if (marks && !mark) {  // past the cube (not for rays within range): sets from here on
          for (const auto* list : {&s.free, &s.occupied})
            for (const auto& k : *list) *marks->At(k) = 0;
          s.free_set.insert(s.free.begin(), s.free.end());
          s.occupied_set.insert(s.occupied.begin(), s.occupied.end());
          s.marked = false;
          marks = nullptr;
        }
        AddOnce(key, mark, bit, set, list);
      };
      for (std::size_t i = s.next_ray; i < end; ++i) {
        const octomap::point3d& p = s.scan[i];
        const bool in_range = (p - s.origin).norm() <= max_range;
        const octomap::point3d ray_end =
            in_range ? p : s.origin + (p - s.origin).normalized() * float(max_range);
        if (tree_->computeRayKeys(s.origin, ray_end, ray))
          for (const octomap::OcTreeKey& k : ray) add(k, VoxelMarks::kFree, &s.free_set, &s.free);
        octomap::OcTreeKey key;
        if (in_range && tree_->coordToKeyChecked(p, key))
          add(key, VoxelMarks::kOccupied, &s.occupied_set, &s.occupied);
      }
    }
    s.next_ray = end;
    if (s.next_ray < s.scan.size()) return true;
    // All rays cast: occupied wins over free (the sets become disjoint, as OctoMap's), and the
    // marks are cleared for the next scan.
    if (config_.discretize) {
      s.free.clear();
      for (const auto& k : s.free_set)
        if (!s.occupied_set.count(k)) s.free.push_back(k);
      s.occupied.assign(s.occupied_set.begin(), s.occupied_set.end());
    } else if (s.marked) {
      std::size_t kept = 0;
      for (const auto& k : s.free) {
        std::uint8_t* mark = marks_->At(k);
        if (!(*mark & VoxelMarks::kOccupied)) s.free[kept++] = k;
        *mark = 0;
      }
      s.free.resize(kept);
      for (const auto& k : s.occupied) *marks_->At(k) = 0;
    } else {
      std::size_t kept = 0;
      for (const auto& k : s.free)
        if (!s.occupied_set.count(k)) s.free[kept++] = k;
      s.free.resize(kept);
    }
    s.free_set.clear();
    s.occupied_set.clear();
    s.cast = true;
    const std::size_t updates = s.free.size() + s.occupied.size();
    s.updates_per_step = s.update_steps == 0
                             ? updates
                             : std::max<std::size_t>(
                                   1, (updates + s.update_steps - 1) / std::size_t(s.update_steps));
    if (s.update_steps > 0) return true;
  }
  // insertPointCloud's second step, a part at a time: the free cells, then the occupied ones.
  // Each cell is updated once in a scan and the free and occupied ones are apart, so the order
  // does not change the map.
  for (std::size_t n = 0; n < s.updates_per_step; ++n) {
    if (s.next_free < s.free.size()) {
      tree_->updateNode(s.free[s.next_free++], /*occupied=*/false, /*lazy_eval=*/false);
    } else if (s.next_occupied < s.occupied.size()) {
      tree_->updateNode(s.occupied[s.next_occupied++], /*occupied=*/true, /*lazy_eval=*/false);
    } else {
      break;
    }
  }
  if (s.next_free < s.free.size() || s.next_occupied < s.occupied.size()) return true;
  pending_.reset();
  return false;
}

void OccupancyMap::Finish() {
  while (Continue()) {
  }
}

Grid2D OccupancyMap::Project() const {
  if (tree_->size() == 0) return Grid2D{};
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  return Project(Eigen::Vector2f(float(x0), float(y0)), Eigen::Vector2f(float(x1), float(y1)));
}

Grid2D OccupancyMap::Project(const Eigen::Vector2f& min, const Eigen::Vector2f& max) const {
  const float res = float(tree_->getResolution());
  GridGeometry g;
  g.resolution = res;
  g.origin = {std::floor(min.x() / res) * res, std::floor(min.y() / res) * res};
  g.width = std::max(0, int(std::ceil((max.x() - g.origin.x()) / res - 1e-4f)));
  g.height = std::max(0, int(std::ceil((max.y() - g.origin.y()) / res - 1e-4f)));
  Grid2D grid(g, Cell::kUnknown);
  if (g.width == 0 || g.height == 0) return grid;
  const double z_lo = config_.floor_margin_m, z_hi = config_.robot_height_m;
  // Leaves may be pruned cubes of many cells: each marks the footprint it covers. Occupied wins
  // over free within a column.
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const double half = 0.5 * it.getSize(), cz = it.getZ();
    if (cz + half <= z_lo || cz - half >= z_hi) continue;
    // Voxels are counted by their centre being inside the band (a leaf larger than one cell
    // counts where it overlaps the band).
    if (it.getSize() <= res * 1.001 && (cz < z_lo || cz > z_hi)) continue;
    const bool occupied = tree_->isNodeOccupied(*it);
    const Eigen::Vector2i a =
        g.CellOf({float(it.getX() - half + 1e-4), float(it.getY() - half + 1e-4)});
    const Eigen::Vector2i b =
        g.CellOf({float(it.getX() + half - 1e-4), float(it.getY() + half - 1e-4)});
    for (int y = std::max(0, a.y()); y <= std::min(g.height - 1, b.y()); ++y) {
      for (int x = std::max(0, a.x()); x <= std::min(g.width - 1, b.x()); ++x) {
        Cell& c = grid.at({x, y});
        if (occupied) {
          c = Cell::kOccupied;
        } else if (c == Cell::kUnknown) {
          c = Cell::kFree;
        }
      }
    }
  }
  return grid;
}

Cell OccupancyMap::Query(const Eigen::Vector3f& p) const {
  const octomap::OcTreeNode* n = tree_->search(double(p.x()), double(p.y()), double(p.z()));
  if (!n) return Cell::kUnknown;
  return tree_->isNodeOccupied(n) ? Cell::kOccupied : Cell::kFree;
}

bool OccupancyMap::Save(const std::string& path, std::string* error) const {
  std::ofstream out(path, std::ios::binary);
  if (!out || !tree_->writeBinaryConst(out) || !out.flush()) {
    *error = "cannot write the map to '" + path + "'";
    return false;
  }
  return true;
}

std::unique_ptr<OccupancyMap> OccupancyMap::Load(const std::string& path,
                                                 const OccupancyConfig& config,
                                                 std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open the map '" + path + "'";
    return nullptr;
  }
  std::string first;
  std::getline(in, first);
  in.seekg(0);
  if (first.rfind("# Octomap OcTree binary file", 0) != 0) {
    *error = "'" + path + "' is not an OctoMap binary (.bt) file";
    return nullptr;
  }
  auto map = std::make_unique<OccupancyMap>(config);
  if (!map->tree_->readBinary(in)) {
    *error = "'" + path + "': the OctoMap data is corrupt or truncated";
    return nullptr;
  }
  // A header's resolution is data too: 1e-7 m made the floor grid 49 TB.
  const double res = map->tree_->getResolution();
  if (!(res >= 0.001 && res <= 10)) {
    char r[32];
    std::snprintf(r, sizeof(r), "%g", res);
    *error = "'" + path + "': map resolution " + r + " m is out of range (0.001 to 10 m)";
    return nullptr;
  }
  if (map->tree_->size() > 0) {
    double x0, y0, z0, x1, y1, z1;
    map->tree_->getMetricMin(x0, y0, z0);
    map->tree_->getMetricMax(x1, y1, z1);
    const double cells = std::ceil((x1 - x0) / res + 1) * std::ceil((y1 - y0) / res + 1);
    if (!(cells <= 1e8)) {
      *error = "'" + path + "': its floor grid would have " + std::to_string(cells) +
               " cells (at most 10^8: " + std::to_string(x1 - x0) + " × " +
               std::to_string(y1 - y0) + " m at " + std::to_string(res) + " m)";
      return nullptr;
    }
  }
  map->config_.resolution_m = float(res);
  return map;
}

std::size_t OccupancyMap::MemoryBytes() const { return tree_->memoryUsage(); }
std::size_t OccupancyMap::Leaves() const { return tree_->getNumLeafNodes(); }

}  // namespace pptrack
