#include "filters/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "filters/radix_sort.hpp"
#include "filters/validate.hpp"

namespace pptrack {
bool VoxelGridConfig::IsValid(std::string* error) const {
  if (!(leaf_size_m > 0.0f) || !std::isfinite(leaf_size_m))
    return Violation(error, "voxel leaf_size_m > 0");
  if (!(min_depth_m >= 0.0f)) return Violation(error, "min_depth_m >= 0");
  if (!(max_depth_m > min_depth_m)) return Violation(error, "max_depth_m > min_depth_m");
  return true;
}

VoxelGridResult VoxelGridFilter(const Cloud& input, const VoxelGridConfig& config) {
  return VoxelGrid(config).Filter(input);
}

VoxelGridResult VoxelGrid::Filter(const Cloud& input) {
  const VoxelGridConfig& config = config_;
  VoxelGridResult result;
  result.points_in = input.size();
  result.cloud.height = 1;
  result.cloud.is_dense = true;
  const float inv_leaf = 1.0f / config.leaf_size_m;  // as PCL: Array4f::Ones() / leaf_size_
  auto cell = [&](float v) { return FloorToInt(v * inv_leaf); };

  // One pass over the input (its memory traffic is most of the cost): every kept point's cell
  // (floor(x / leaf), floor(y / leaf), floor(z / leaf)), summed into that voxel's accumulator in
  // input order. Neighbouring pixels mostly share a voxel, so the hash table (open addressing)
  // is consulted only when the cell changes. The table is sized from the previous frame's voxel
  // count (load <= 1/4) and doubled when half full.
  std::size_t capacity = 1024;
  while (capacity < 4 * voxels_.size()) capacity *= 2;
  table_.assign(capacity, kEmpty);
  shift_ = 64 - __builtin_ctzll(capacity);
  voxels_.clear();
  auto slot_of = [&](const Cell& c) -> std::uint32_t {
    const std::size_t mask = table_.size() - 1;
    for (std::size_t h = Hash(c);; h = (h + 1) & mask) {
      const std::uint32_t s = table_[h];
      if (s == kEmpty) {
        table_[h] = std::uint32_t(voxels_.size());
        voxels_.push_back(Accumulator{c});
        if (2 * voxels_.size() > table_.size()) Grow();
        return std::uint32_t(voxels_.size() - 1);
      }
      if (voxels_[s].cell == c) return s;
    }
  };
  // The voxel of the current run is summed in registers: loaded when the run starts, stored when
  // it ends, so every voxel still sums its points one by one in input order.
  Cell current_cell{};
  std::uint32_t current = kEmpty;
  Accumulator run{};
  for (const PointT& p : input) {
    // v - v is 0 for a finite v and NaN for NaN or ±inf: one test for all three coordinates.
    if (!((p.x - p.x) + (p.y - p.y) + (p.z - p.z) == 0.0f)) continue;
    ++result.points_finite;
    if (!(p.z >= config.min_depth_m && p.z <= config.max_depth_m)) continue;
    ++result.points_in_range;
    const Cell c{cell(p.x), cell(p.y), cell(p.z)};
    if (current == kEmpty || !(c == current_cell)) {
      if (current != kEmpty) voxels_[current] = run;
      current = slot_of(c);
      current_cell = c;
      run = voxels_[current];
    }
    ++run.count;
    run.x += p.x, run.y += p.y, run.z += p.z;
    run.r += p.r, run.g += p.g, run.b += p.b, run.a += p.a;
  }
  if (current != kEmpty) voxels_[current] = run;
  if (voxels_.empty()) return result;

  // PCL's linear key (i - min_i) + (j - min_j)·dx + (k - min_k)·dx·dy; the bounds of the cells
  // of the points are those of the voxels.
  std::int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX};
  std::int32_t hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (const Accumulator& v : voxels_)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v.cell.c[a]);
      hi[a] = std::max(hi[a], v.cell.c[a]);
    }
  const std::int64_t dx = std::int64_t(hi[0]) - lo[0] + 1;
  const std::int64_t dy = std::int64_t(hi[1]) - lo[1] + 1;
  const std::int64_t dz = std::int64_t(hi[2]) - lo[2] + 1;
  if (dx * dy * dz > std::int64_t(INT32_MAX)) {
    result.error = "voxel leaf size too small for the cloud's extent (voxel index would overflow)";
    return result;
  }
  keys_.resize(voxels_.size());
  for (std::uint32_t s = 0; s < voxels_.size(); ++s) {
    const Cell& c = voxels_[s].cell;
    const auto key = static_cast<std::uint32_t>((c.c[0] - lo[0]) + (c.c[1] - lo[1]) * dx +
                                                (c.c[2] - lo[2]) * dx * dy);
    keys_[s] = std::uint64_t(key) << 32 | s;
  }
  // Every voxel has a key of its own, so any sort by key gives PCL's order; a radix sort over the
  // key's bits (at most 31: the index fits an int) is several times std::sort's speed here.
  RadixSortBits(&keys_, &sort_buffer_, 32, BitsFor(std::uint64_t(dx * dy * dz - 1)));

  // One centroid per voxel in key order (pcl::CentroidPoint: float sums, truncated colour).
  result.cloud.resize(keys_.size());
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const Accumulator& v = voxels_[std::uint32_t(keys_[i])];
    const auto cnt = static_cast<float>(v.count);
    PointT& out = result.cloud[i];
    out.x = v.x / cnt;
    out.y = v.y / cnt;
    out.z = v.z / cnt;
    out.r = static_cast<std::uint8_t>(v.r / cnt);
    out.g = static_cast<std::uint8_t>(v.g / cnt);
    out.b = static_cast<std::uint8_t>(v.b / cnt);
    out.a = static_cast<std::uint8_t>(v.a / cnt);
  }
  return result;
}

void VoxelGrid::Grow() {
  table_.assign(table_.size() * 2, kEmpty);
  shift_ = 64 - __builtin_ctzll(table_.size());
  const std::size_t mask = table_.size() - 1;
  for (std::uint32_t s = 0; s < voxels_.size(); ++s) {
    std::size_t h = Hash(voxels_[s].cell);
    while (table_[h] != kEmpty) h = (h + 1) & mask;
    table_[h] = s;
  }
}

}  // namespace pptrack
