#include "filters/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pptrack {
namespace {

struct KeyedIndex {
  std::uint32_t
      key;  ///< linear voxel index, PCL's (i - min_i) + (j - min_j)·dx + (k - min_k)·dx·dy
  std::uint32_t point;  ///< index into the input cloud
};

/// LSD radix sort on 16-bit digits; stable, so points of one voxel stay in input order.
void RadixSortByKey(std::vector<KeyedIndex>& items, std::uint32_t max_key) {
  std::vector<KeyedIndex> buffer(items.size());
  std::vector<std::uint32_t> count(1u << 16);
  for (int shift = 0; shift < 32; shift += 16) {
    if (shift > 0 && (max_key >> shift) == 0) break;
    std::fill(count.begin(), count.end(), 0u);
    for (const auto& it : items) ++count[(it.key >> shift) & 0xFFFFu];
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t n = c;
      c = sum;
      sum += n;
    }
    for (const auto& it : items) buffer[count[(it.key >> shift) & 0xFFFFu]++] = it;
    items.swap(buffer);
  }
}

}  // namespace

bool VoxelGridConfig::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("Violated constraint: ") + what;
    return false;
  };
  if (!(leaf_size_m > 0.0f) || !std::isfinite(leaf_size_m)) return fail("voxel leaf_size_m > 0");
  if (!(min_depth_m >= 0.0f)) return fail("min_depth_m >= 0");
  if (!(max_depth_m > min_depth_m)) return fail("max_depth_m > min_depth_m");
  return true;
}

VoxelGridResult VoxelGridFilter(const Cloud& input, const VoxelGridConfig& config) {
  VoxelGridResult result;
  result.points_in = input.size();
  const float inv_leaf = 1.0f / config.leaf_size_m;  // as PCL: Array4f::Ones() / leaf_size_

  // Pass 1: keep finite, in-range points and their integer voxel coordinates.
  std::vector<std::int32_t> ijk;
  std::vector<std::uint32_t> kept;
  ijk.reserve(input.size() * 3);
  kept.reserve(input.size());
  std::int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX};
  std::int32_t hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (std::uint32_t i = 0; i < input.size(); ++i) {
    const PointT& p = input[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++result.points_finite;
    if (p.z < config.min_depth_m || p.z > config.max_depth_m) continue;
    const float v[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) {
      const auto c = static_cast<std::int32_t>(std::floor(v[a] * inv_leaf));
      ijk.push_back(c);
      lo[a] = std::min(lo[a], c);
      hi[a] = std::max(hi[a], c);
    }
    kept.push_back(i);
  }
  result.points_in_range = kept.size();
  result.cloud.height = 1;
  result.cloud.is_dense = true;
  if (kept.empty()) return result;

  const std::int64_t dx = std::int64_t(hi[0]) - lo[0] + 1;
  const std::int64_t dy = std::int64_t(hi[1]) - lo[1] + 1;
  const std::int64_t dz = std::int64_t(hi[2]) - lo[2] + 1;
  if (dx * dy * dz > std::int64_t(INT32_MAX)) {
    result.error = "voxel leaf size too small for the cloud's extent (voxel index would overflow)";
    return result;
  }

  // Pass 2: linear keys in PCL's order, sorted.
  std::vector<KeyedIndex> items(kept.size());
  for (std::size_t n = 0; n < kept.size(); ++n) {
    const std::int32_t* c = &ijk[3 * n];
    items[n].key =
        static_cast<std::uint32_t>((c[0] - lo[0]) + (c[1] - lo[1]) * dx + (c[2] - lo[2]) * dx * dy);
    items[n].point = kept[n];
  }
  RadixSortByKey(items, static_cast<std::uint32_t>(dx * dy * dz - 1));

  // Pass 3: one centroid per run of equal keys (pcl::CentroidPoint: float sums, truncated colour).
  result.cloud.reserve(items.size() / 4 + 1);
  for (std::size_t begin = 0; begin < items.size();) {
    std::size_t end = begin + 1;
    while (end < items.size() && items[end].key == items[begin].key) ++end;
    float sx = 0, sy = 0, sz = 0, sr = 0, sg = 0, sb = 0, sa = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const PointT& p = input[items[k].point];
      sx += p.x;
      sy += p.y;
      sz += p.z;
      sr += p.r;
      sg += p.g;
      sb += p.b;
      sa += p.a;
    }
    const auto n = static_cast<float>(end - begin);
    PointT out;
    out.x = sx / n;
    out.y = sy / n;
    out.z = sz / n;
    out.r = static_cast<std::uint8_t>(sr / n);
    out.g = static_cast<std::uint8_t>(sg / n);
    out.b = static_cast<std::uint8_t>(sb / n);
    out.a = static_cast<std::uint8_t>(sa / n);
    result.cloud.push_back(out);
    begin = end;
  }
  return result;
}

}  // namespace pptrack
