#include "mapping/occupancy.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>

#include "filters/radix_sort.hpp"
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
  bool marked = false;                 // the marks are used (else the sets)
  bool cast = false;                   // every ray is cast; the updates are being applied
  std::vector<std::uint64_t> updates;  // once cast: MortonUpdate of every cell, sorted
  std::vector<std::uint64_t> sort_buffer;
  std::size_t next_update = 0, updates_per_step = 0;
  int update_steps = 1;  // calls that apply the updates
  bool sorted = false;
};

/// A byte per cell of the box of cells a scan's rays pass through (from its origin to the ends
/// of its rays, which bound every cell of each ray): whether a cell is in the scan's free list,
/// and in its occupied one. Deciding that a cell is new costs a byte read instead of the hash
/// set's search and, for a new one, a node allocation. A Kinect scan's box is about a megabyte,
/// zeroed at the start of the scan (its buffer is kept from scan to scan).
struct OccupancyMap::VoxelMarks {
  static constexpr std::uint8_t kFree = 1, kOccupied = 2;
  std::vector<std::uint8_t> bytes;
  int dims[3] = {0, 0, 0};
  octomap::OcTreeKey corner;  // the box's lowest key

  // The box [lo, hi] (keys); false when it would be over 64 M cells.
  bool Reset(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    long long n = 1;
    for (int i = 0; i < 3; ++i) {
      dims[i] = int(hi[i]) - int(lo[i]) + 1;
      n *= dims[i];
    }
    if (n > (1LL << 26)) return false;
    corner = lo;
    bytes.assign(std::size_t(n), 0);
    return true;
  }
  std::uint8_t* At(const octomap::OcTreeKey& k) {
    const int x = int(octomap::key_type(k[0] - corner[0])),
              y = int(octomap::key_type(k[1] - corner[1])),
              z = int(octomap::key_type(k[2] - corner[2]));
    if (x >= dims[0] || y >= dims[1] || z >= dims[2]) return nullptr;
    return bytes.data() + (std::size_t(x) * dims[1] + y) * dims[2] + z;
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
  changed_.all = true;  // where, OctoMap does not say
}

void OccupancyMap::BeginInsert(const std::vector<Eigen::Vector3f>& points,
                               const Eigen::Vector3f& sensor,
                               const std::vector<Eigen::Vector2f>& people, int steps) {
  Finish();
  pending_ = std::make_unique<PendingScan>();
  PendingScan& s = *pending_;
  s.scan = WithoutPeople(points, people, config_.person_radius_m);
  s.origin = octomap::point3d(sensor.x(), sensor.y(), sensor.z());
  // The rays take about 60 % of the time, sorting the cells 15–20 % and updating them the rest
  // (five_people.pcd: 5.7, 1.1 and 2.4 ms), so of four steps three cast rays (the third also
  // sorts) and one updates; a quarter of the steps update (at least one).
  steps = std::max(1, steps);
  const int ray_steps = steps <= 2 ? 1 : steps - std::max(1, steps / 4);
  s.update_steps = steps - ray_steps;  // 0: all in one call
  s.rays_per_step = std::max<std::size_t>(1, (s.scan.size() + ray_steps - 1) / ray_steps);
  // The marks' box: the origin's cell and every ray's end cell (a ray cut at the maximum range
  // ends there), one cell more on each side.
  octomap::OcTreeKey lo, hi, key;
  s.marked = !config_.discretize && tree_->coordToKeyChecked(s.origin, lo);
  hi = lo;
  for (std::size_t i = 0; s.marked && i < s.scan.size(); ++i) {
    const octomap::point3d& p = s.scan[i];
    const bool in_range = (p - s.origin).norm() <= config_.max_range_m;
    const octomap::point3d end =
        in_range ? p : s.origin + (p - s.origin).normalized() * config_.max_range_m;
    if (!tree_->coordToKeyChecked(end, key)) continue;  // its ray is not cast either
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], key[a]);
      hi[a] = std::max(hi[a], key[a]);
    }
  }
  for (int a = 0; s.marked && a < 3; ++a) {
    lo[a] = octomap::key_type(std::max(0, int(lo[a]) - 1));
    hi[a] = octomap::key_type(std::min(0xffff, int(hi[a]) + 1));
  }
  s.marked = s.marked && marks_->Reset(lo, hi);
}

namespace {

// A cell's update as a number: its key's Morton code (bits 3i + 1 … 3i + 3: its child index at
// depth 15 − i, as OctoMap's computeChildIdx) and in bit 0 whether it is occupied.
std::uint64_t MortonUpdate(const octomap::OcTreeKey& k, bool occupied) {
  std::uint64_t code = 0;
  for (int i = 15; i >= 0; --i)
    code = (code << 3) | (std::uint64_t((k[0] >> i) & 1) | std::uint64_t((k[1] >> i) & 1) << 1 |
                          std::uint64_t((k[2] >> i) & 1) << 2);
  return code << 1 | std::uint64_t(occupied);
}

// One axis's key (0: x, 1: y, 2: z) of a Morton update: every third bit, gathered.
int MortonAxis(std::uint64_t update, int axis) {
  std::uint64_t x = (update >> (1 + axis)) & 0x1249249249249249ULL;
  x = (x ^ (x >> 2)) & 0x10c30c30c30c30c3ULL;
  x = (x ^ (x >> 4)) & 0x100f00f00f00f00fULL;
  x = (x ^ (x >> 8)) & 0x001f0000ff0000ffULL;
  x = (x ^ (x >> 16)) & 0x001f00000000ffffULL;
  x = (x ^ (x >> 32)) & 0x00000000001fffffULL;
  return int(x);
}

octomap::OcTreeKey MortonKey(std::uint64_t update) {
  return octomap::OcTreeKey(octomap::key_type(MortonAxis(update, 0)),
                            octomap::key_type(MortonAxis(update, 1)),
                            octomap::key_type(MortonAxis(update, 2)));
}

// OctoMap's computeRayKeys (OcTreeBaseImpl.hxx: Amanatides & Woo's 3-D DDA) step for step, in
// the same float and double arithmetic, each key handed to `visit` instead of stored in a KeyRay
// and read back: the cells from the origin's to the one before the end's. False, with nothing
// visited, when an end lies outside the tree (OctoMap also prints a warning then).
template <class Visit>
bool CastRay(const octomap::OcTree& tree, const octomap::point3d& origin,
             const octomap::point3d& end, const Visit& visit) {
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end))
    return false;
  if (key_origin == key_end) return true;
  visit(key_origin);
  octomap::point3d direction = end - origin;
  const float length = float(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  octomap::OcTreeKey current = key_origin;
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : direction(i) < 0.0 ? -1 : 0;
    if (step[i] != 0) {
      double border = tree.keyToCoord(current[i]);  // the cell's corner the ray heads for
      border += float(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  for (;;) {
    const unsigned dim =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    current[dim] += step[dim];
    t_max[dim] += t_delta[dim];
    if (current == key_end) break;
    // past the end point: the ray has left its last cell
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) break;
    visit(current);
  }
  return true;
}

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
    // ray by ray into the scan's lists, each cell once — free cells along each ray, its end cell
    // occupied when it is within range, else the ray cut at max range and free only — with its
    // last step, the free cells that are also occupied dropped, done once when all are cast.
    // With discretize: OctoMap's computeDiscreteUpdate on each part; the same sets once united.
    const std::size_t end = std::min(s.scan.size(), s.next_ray + s.rays_per_step);
    const double max_range = config_.max_range_m;
    if (config_.discretize) {
      octomap::Pointcloud part;
      part.reserve(end - s.next_ray);
      for (std::size_t i = s.next_ray; i < end; ++i) part.push_back(s.scan[i]);
      tree_->computeDiscreteUpdate(part, s.origin, s.free_set, s.occupied_set, max_range);
    } else {
      VoxelMarks* marks = s.marked ? marks_.get() : nullptr;
      auto add = [&](const octomap::OcTreeKey& key, std::uint8_t bit, octomap::KeySet* set,
                     std::vector<octomap::OcTreeKey>* list) {
        std::uint8_t* mark = marks ? marks->At(key) : nullptr;
        if (marks && !mark) {  // past the box (cannot happen): sets from here on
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
        CastRay(*tree_, s.origin, ray_end, [&](const octomap::OcTreeKey& k) {
          add(k, VoxelMarks::kFree, &s.free_set, &s.free);
        });
        octomap::OcTreeKey key;
        if (in_range && tree_->coordToKeyChecked(p, key))
          add(key, VoxelMarks::kOccupied, &s.occupied_set, &s.occupied);
      }
    }
    s.next_ray = end;
    if (s.next_ray < s.scan.size()) return true;
    s.cast = true;
  }
  if (!s.sorted) {
    // Occupied wins over free (the sets become disjoint, as OctoMap's), and every update becomes a
    // Morton code (the key's child index at each depth, from the root) with the kind in bit 0,
    // sorted: the cells of each subtree together.
    s.updates.reserve(s.free.size() + s.free_set.size() + s.occupied.size() +
                      s.occupied_set.size());
    if (config_.discretize) {
      for (const auto& k : s.free_set)
        if (!s.occupied_set.count(k)) s.updates.push_back(MortonUpdate(k, false));
      for (const auto& k : s.occupied_set) s.updates.push_back(MortonUpdate(k, true));
    } else if (s.marked) {
      for (const auto& k : s.free)
        if (!(*marks_->At(k) & VoxelMarks::kOccupied)) s.updates.push_back(MortonUpdate(k, false));
      for (const auto& k : s.occupied) s.updates.push_back(MortonUpdate(k, true));
    } else {
      for (const auto& k : s.free)
        if (!s.occupied_set.count(k)) s.updates.push_back(MortonUpdate(k, false));
      for (const auto& k : s.occupied) s.updates.push_back(MortonUpdate(k, true));
    }
    s.free = {};
    s.occupied = {};
    s.free_set.clear();
    s.occupied_set.clear();
    // Morton updates have 49 bits: four passes of 13 bits, the high levels of a scan's keys
    // (mostly the same for all) skipped.
    RadixSortBits(&s.updates, &s.sort_buffer, 0, 49);
    s.sort_buffer = {};
    s.sorted = true;
    const std::size_t updates = s.updates.size();
    s.updates_per_step = s.update_steps == 0
                             ? updates
                             : std::max<std::size_t>(
                                   1, (updates + s.update_steps - 1) / std::size_t(s.update_steps));
    if (s.update_steps > 0) return true;  // sorted with the last rays
  }
  // insertPointCloud's second step, a part of the cells at a time.
  const std::size_t end = std::min(s.updates.size(), s.next_update + s.updates_per_step);
  ApplyUpdates(s.updates.data() + s.next_update, s.updates.data() + end);
  s.next_update = end;
  if (s.next_update < s.updates.size()) return true;
  pending_.reset();
  return false;
}

// The updates [begin, end) (Morton order, distinct cells), exactly as OctoMap's updateNode(key,
// occupied, lazy_eval = false) one after the other in that order — insertPointCloud updates the
// same cells, each once, free and occupied apart, so the order changes nothing — but each node
// on the way is visited once for all the cells below it instead of once per cell: a subtree's
// cells are applied, then the node is pruned if its children have become equal leaves, else
// takes their largest occupancy (updateNode does that after every cell). What updateNode's early
// abort skips — a cell whose voxel (itself or the pruned node standing for it) is clamped in
// the update's direction already — is skipped, and a node none of whose cells changed is not
// revisited, as updateNode would not.
void OccupancyMap::ApplyUpdates(const std::uint64_t* begin, const std::uint64_t* end) {
  if (begin == end) return;
  if (!tree_->getRoot()) {  // OctoMap makes the root for the first update
    tree_->updateNode(MortonKey(*begin), bool(*begin & 1), /*lazy_eval=*/false);
    changed_.all = true;
    ++begin;
  }
  // The floor columns changed: those of the updated voxels in the floor grid's band, and of
  // the nodes pruned or expanded that reach into it (a pruned node counts where it overlaps the
  // band, its voxels where their centres lie in it: ProjectAll); voxels above or below the band
  // and nodes apart from it change no column.
  if (begin == end) return;
  band_[0] = std::max(0, int(tree_->coordToKey(double(config_.floor_margin_m))) - 1);
  band_[1] = std::min(0xffff, int(tree_->coordToKey(double(config_.robot_height_m))) + 1);
  int lo[2] = {0xffff, 0xffff}, hi[2] = {0, 0};      // every update's column
  int blo[2] = {0xffff, 0xffff}, bhi[2] = {-1, -1};  // the in-band ones'
  for (const std::uint64_t* u = begin; u != end; ++u) {
    const int k[3] = {MortonAxis(*u, 0), MortonAxis(*u, 1), MortonAxis(*u, 2)};
    const bool in_band = k[2] >= band_[0] && k[2] <= band_[1];
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], k[a]);
      hi[a] = std::max(hi[a], k[a]);
      if (in_band) {
        blo[a] = std::min(blo[a], k[a]);
        bhi[a] = std::max(bhi[a], k[a]);
      }
    }
  }
  // New leaves are only where cells are updated: inside the bounds' columns, the bounds stand.
  for (int a = 0; a < 2; ++a)
    if (lo[a] < bounds_keys_[a] || hi[a] > bounds_keys_[2 + a]) bounds_valid_ = false;
  for (int a = 0; a < 2; ++a) restructured_lo_[a] = 0xffff, restructured_hi_[a] = -1;
  ApplyRecurs(tree_->getRoot(), false, 0, begin, end);
  for (int a = 0; a < 2; ++a) {
    blo[a] = std::min(blo[a], restructured_lo_[a]);
    bhi[a] = std::max(bhi[a], restructured_hi_[a]);
  }
  if (bhi[0] >= blo[0] && bhi[1] >= blo[1]) Changed(blo, bhi);
}

// A node at `depth` on the way to the update `u` was pruned or expanded: its columns are
// changed if it reaches into the band.
void OccupancyMap::Restructured(std::uint64_t u, int depth) {
  const int size = 1 << (int(tree_->getTreeDepth()) - depth);
  const int z0 = MortonAxis(u, 2) & ~(size - 1);
  if (z0 > band_[1] || z0 + size - 1 < band_[0]) return;
  for (int a = 0; a < 2; ++a) {
    const int k0 = MortonAxis(u, a) & ~(size - 1);
    restructured_lo_[a] = std::min(restructured_lo_[a], k0);
    restructured_hi_[a] = std::max(restructured_hi_[a], k0 + size - 1);
  }
}

bool OccupancyMap::ApplyRecurs(octomap::OcTreeNode* node, bool just_created, int depth,
                               const std::uint64_t* begin, const std::uint64_t* end) {
  const int depth_max = int(tree_->getTreeDepth());
  const float hit = tree_->getProbHitLog(), miss = tree_->getProbMissLog();
  const float lo = tree_->getClampingThresMinLog(), hi = tree_->getClampingThresMaxLog();
  const bool leaf = !tree_->nodeHasChildren(node);
  if (leaf && !just_created) {
    // The voxel of every cell below: cells it is clamped for are left out (the early abort).
    const float v = node->getLogOdds();
    const bool occupied_done = v >= hi, free_done = v <= lo;
    if (occupied_done || free_done) {
      std::uint64_t* out = const_cast<std::uint64_t*>(begin);
      for (const std::uint64_t* u = begin; u != end; ++u)
        if (!((*u & 1) ? occupied_done : free_done)) *out++ = *u;
      end = out;
      if (begin == end) return false;
    }
  }
  if (depth == depth_max) {  // one cell (distinct keys)
    tree_->updateNodeLogOdds(node, (*begin & 1) ? hit : miss);
    return true;
  }
  const int shift = 3 * (depth_max - 1 - depth) + 1;
  bool changed = false;
  for (const std::uint64_t* b = begin; b != end;) {
    const unsigned pos = unsigned(*b >> shift) & 7u;
    const std::uint64_t* e = b + 1;
    while (e != end && (unsigned(*e >> shift) & 7u) == pos) ++e;
    bool created = false;
    if (!tree_->nodeChildExists(node, pos)) {
      if (!tree_->nodeHasChildren(node) && !just_created) {
        tree_->expandNode(node);  // a pruned node: its eight children take its value
        Restructured(*b, depth);
      } else {
        tree_->createNodeChild(node, pos);
        created = true;
      }
    }
    changed |= ApplyRecurs(tree_->getNodeChild(node, pos), created, depth + 1, b, e);
    b = e;
  }
  if (changed) {
    if (tree_->pruneNode(node)) {
      Restructured(*begin, depth);
    } else {
      node->updateOccupancyChildren();
    }
  }
  return changed;
}

void OccupancyMap::Finish() {
  while (Continue()) {
  }
}

namespace {

GridGeometry FloorGeometry(float res, const Eigen::Vector2f& min, const Eigen::Vector2f& max) {
  GridGeometry g;
  g.resolution = res;
  g.origin = {std::floor(min.x() / res) * res, std::floor(min.y() / res) * res};
  g.width = std::max(0, int(std::ceil((max.x() - g.origin.x()) / res - 1e-4f)));
  g.height = std::max(0, int(std::ceil((max.y() - g.origin.y()) / res - 1e-4f)));
  return g;
}

// Marks each leaf's footprint within the cells [lo, hi] of `grid`: a leaf counts where it lies in
// the band [z_lo, z_hi], a voxel by its centre, a larger (pruned) leaf where it overlaps; occupied
// wins over free within a column.
// Marks one leaf's footprint within the cells [lo, hi] of `grid`: a leaf counts where it lies in
// the band [z_lo, z_hi], a voxel by its centre, a larger (pruned) leaf where it overlaps;
// occupied wins over free within a column.
void MarkLeaf(double x, double y, double z, double size, bool occupied, double res, double z_lo,
              double z_hi, const Eigen::Vector2i& lo, const Eigen::Vector2i& hi, Grid2D* grid) {
  const double half = 0.5 * size;
  if (z + half <= z_lo || z - half >= z_hi) return;
  if (size <= res * 1.001 && (z < z_lo || z > z_hi)) return;
  const GridGeometry& g = grid->geometry;
  const Eigen::Vector2i a = g.CellOf({float(x - half + 1e-4), float(y - half + 1e-4)});
  const Eigen::Vector2i b = g.CellOf({float(x + half - 1e-4), float(y + half - 1e-4)});
  for (int cy = std::max(lo.y(), a.y()); cy <= std::min(hi.y(), b.y()); ++cy) {
    for (int cx = std::max(lo.x(), a.x()); cx <= std::min(hi.x(), b.x()); ++cx) {
      Cell& c = grid->at({cx, cy});
      if (occupied) {
        c = Cell::kOccupied;
      } else if (c == Cell::kUnknown) {
        c = Cell::kFree;
      }
    }
  }
}

// Every leaf, through OctoMap's leaf iterator.
void MarkLeaves(const octomap::OcTree& tree, double z_lo, double z_hi, const Eigen::Vector2i& lo,
                const Eigen::Vector2i& hi, Grid2D* grid) {
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    MarkLeaf(it.getX(), it.getY(), it.getZ(), it.getSize(), tree.isNodeOccupied(*it), res, z_lo,
             z_hi, lo, hi, grid);
}

// The leaves below `node` (key `key` at `depth`) with the keys OctoMap's leaf iterators give
// them, without their stack: a child (key, half its size in keys) is entered where
// enter(child, offset) holds, and leaf(node, key, depth) is called at each leaf reached.
template <class Enter, class Leaf>
void WalkLeaves(const octomap::OcTree& tree, const octomap::OcTreeNode* node,
                const octomap::OcTreeKey& key, int depth, const Enter& enter, const Leaf& leaf) {
  const int depth_max = int(tree.getTreeDepth());
  if (depth < depth_max && tree.nodeHasChildren(node)) {
    const octomap::key_type offset = octomap::key_type((1u << (depth_max - 1)) >> (depth + 1));
    octomap::OcTreeKey child;
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(node, i)) continue;
      octomap::computeChildKey(i, offset, key, child);
      if (enter(child, offset))
        WalkLeaves(tree, tree.getNodeChild(node, i), child, depth + 1, enter, leaf);
    }
    return;
  }
  leaf(node, key, depth);
}

// The leaves of the nodes whose keys meet the box [min, max], walked down from `node` (key `key`
// at `depth`): the nodes, keys and coordinates of OctoMap's leaf_bbx_iterator, without its stack.
struct BoxLeaves {
  const octomap::OcTree& tree;
  octomap::OcTreeKey min, max;
  double res, z_lo, z_hi;
  Eigen::Vector2i lo, hi;
  Grid2D* grid;

  void Visit(const octomap::OcTreeNode* node, const octomap::OcTreeKey& key, int depth) const {
    const auto meets = [&](const octomap::OcTreeKey& child, octomap::key_type offset) {
      for (int a = 0; a < 3; ++a)
        if (!(min[a] <= child[a] + offset && max[a] >= child[a] - offset)) return false;
      return true;
    };
    WalkLeaves(tree, node, key, depth, meets,
               [&](const octomap::OcTreeNode* n, const octomap::OcTreeKey& k, int d) {
                 MarkLeaf(tree.keyToCoord(k[0], unsigned(d)), tree.keyToCoord(k[1], unsigned(d)),
                          tree.keyToCoord(k[2], unsigned(d)), tree.getNodeSize(unsigned(d)),
                          tree.isNodeOccupied(n), res, z_lo, z_hi, lo, hi, grid);
               });
  }
};

// The x, y bounds of the leaves that reach within a cell of the columns [lo, hi] (x, y keys)
// or past them, computed as OctoMap's calcMinMax computes them from its leaf iterator (the same
// keys, centres and sizes): a leaf's near corner is its centre − size / 2, its far corner that
// + size. Into b = {min x, min y, max x, max y}, lowered and raised.
struct EdgeLeaves {
  const octomap::OcTree& tree;
  int lo[2], hi[2];
  double* b;

  void Visit(const octomap::OcTreeNode* node, const octomap::OcTreeKey& key, int depth) const {
    // Its columns (child ± offset, a little wide) near an edge or past it.
    const auto at_edge = [&](const octomap::OcTreeKey& child, octomap::key_type offset) {
      for (int a = 0; a < 2; ++a)
        if (int(child[a]) - int(offset) <= lo[a] + 1 || int(child[a]) + int(offset) >= hi[a] - 1)
          return true;
      return false;
    };
    WalkLeaves(tree, node, key, depth, at_edge,
               [&](const octomap::OcTreeNode*, const octomap::OcTreeKey& k, int d) {
                 const double size = tree.getNodeSize(unsigned(d)), half = size / 2.0;
                 double x = tree.keyToCoord(k[0], unsigned(d)) - half;
                 double y = tree.keyToCoord(k[1], unsigned(d)) - half;
                 if (x < b[0]) b[0] = x;
                 if (y < b[1]) b[1] = y;
                 x += size;
                 y += size;
                 if (x > b[2]) b[2] = x;
                 if (y > b[3]) b[3] = y;
               });
  }
};

}  // namespace

void OccupancyMap::Changed(const int lo[2], const int hi[2]) {
  for (int a = 0; a < 2; ++a) {
    changed_.lo[a] = changed_.any ? std::min(changed_.lo[a], lo[a]) : lo[a];
    changed_.hi[a] = changed_.any ? std::max(changed_.hi[a], hi[a]) : hi[a];
  }
  changed_.any = true;
}

void OccupancyMap::Bounds(double min[2], double max[2]) const {
  if (tree_->size() == 0) {
    min[0] = min[1] = max[0] = max[1] = 0.0;
    return;
  }
  // OctoMap's bounds (a pass over every leaf, 3 ms on a 130 000-leaf map) after Insert and the
  // first time; after spread insertions they stand while the cells updated lie within their
  // columns, and otherwise come from the leaves at the old bounds' edges or past them: a spread
  // insertion never removes a leaf (pruned and expanded nodes cover what they covered), so no
  // leaf further in can be a bound, and those leaves give OctoMap's very values.
  if (changed_.all || !bounds_known_) {
    double z0, z1;
    tree_->getMetricMin(bounds_[0], bounds_[1], z0);
    tree_->getMetricMax(bounds_[2], bounds_[3], z1);
  } else if (!bounds_valid_) {
    const int depth = int(tree_->getTreeDepth());
    const octomap::key_type root_key = octomap::key_type(1u << (depth - 1));
    for (int a = 0; a < 2; ++a) {
      bounds_[a] = std::numeric_limits<double>::max();
      bounds_[2 + a] = -std::numeric_limits<double>::max();
    }
    const EdgeLeaves walk{
        *tree_, {bounds_keys_[0], bounds_keys_[1]}, {bounds_keys_[2], bounds_keys_[3]}, bounds_};
    walk.Visit(tree_->getRoot(), octomap::OcTreeKey(root_key, root_key, root_key), 0);
  }
  if (!bounds_valid_ || changed_.all) {
    const double half = 0.5 * tree_->getResolution();
    for (int a = 0; a < 2; ++a) {
      bounds_keys_[a] = tree_->coordToKey(bounds_[a] + half);
      bounds_keys_[2 + a] = tree_->coordToKey(bounds_[2 + a] - half);
    }
    bounds_valid_ = bounds_known_ = true;
  }
  min[0] = bounds_[0], min[1] = bounds_[1], max[0] = bounds_[2], max[1] = bounds_[3];
}

Grid2D OccupancyMap::Project() const {
  if (tree_->size() == 0) return Grid2D{};
  double lo[2], hi[2];
  Bounds(lo, hi);
  const Eigen::Vector2f min{float(lo[0]), float(lo[1])}, max{float(hi[0]), float(hi[1])};
  if (!projected_valid_ || changed_.all) {
    projected_ = Project(min, max);
    projected_valid_ = true;
    changed_ = Change{};
    return projected_;
  }
  // Only the columns the scans since the last projection changed are projected again: the
  // rest of the grid is what it was (moved when the map grew), unknown where it is new.
  const GridGeometry g = FloorGeometry(float(tree_->getResolution()), min, max);
  const GridGeometry& old = projected_.geometry;
  if (!changed_.any && g.width == old.width && g.height == old.height && g.origin == old.origin)
    return projected_;
  Grid2D grid(g, Cell::kUnknown);
  const int ox = int(std::lround((old.origin.x() - g.origin.x()) / g.resolution));
  const int oy = int(std::lround((old.origin.y() - g.origin.y()) / g.resolution));
  for (int y = 0; y < old.height; ++y)
    for (int x = 0; x < old.width; ++x) {
      const Eigen::Vector2i c(x + ox, y + oy);
      if (g.Contains(c)) grid.at(c) = projected_.at({x, y});
    }
  if (changed_.any) {
    const double z_lo = config_.floor_margin_m, z_hi = config_.robot_height_m;
    const octomap::OcTreeKey lo(octomap::key_type(changed_.lo[0]),
                                octomap::key_type(changed_.lo[1]), tree_->coordToKey(z_lo));
    const octomap::OcTreeKey hi(octomap::key_type(changed_.hi[0]),
                                octomap::key_type(changed_.hi[1]), tree_->coordToKey(z_hi));
    const auto centre = [&](const octomap::OcTreeKey& k) {
      return g.CellOf({float(tree_->keyToCoord(k[0])), float(tree_->keyToCoord(k[1]))});
    };
    const Eigen::Vector2i a = centre(lo).cwiseMax(Eigen::Vector2i(0, 0));
    const Eigen::Vector2i b = centre(hi).cwiseMin(Eigen::Vector2i(g.width - 1, g.height - 1));
    for (int y = a.y(); y <= b.y(); ++y)
      for (int x = a.x(); x <= b.x(); ++x) grid.at({x, y}) = Cell::kUnknown;
    const octomap::key_type root_key = octomap::key_type(1u << (tree_->getTreeDepth() - 1));
    const BoxLeaves walk{*tree_, lo, hi, tree_->getResolution(), z_lo, z_hi, a, b, &grid};
    walk.Visit(tree_->getRoot(), octomap::OcTreeKey(root_key, root_key, root_key), 0);
  }
  projected_ = std::move(grid);
  changed_ = Change{};
  return projected_;
}

Grid2D OccupancyMap::ProjectAll() const {
  if (tree_->size() == 0) return Grid2D{};
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  return Project({float(x0), float(y0)}, {float(x1), float(y1)});
}

Grid2D OccupancyMap::Project(const Eigen::Vector2f& min, const Eigen::Vector2f& max) const {
  const GridGeometry g = FloorGeometry(float(tree_->getResolution()), min, max);
  Grid2D grid(g, Cell::kUnknown);
  if (g.width == 0 || g.height == 0) return grid;
  MarkLeaves(*tree_, config_.floor_margin_m, config_.robot_height_m, {0, 0},
             {g.width - 1, g.height - 1}, &grid);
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
