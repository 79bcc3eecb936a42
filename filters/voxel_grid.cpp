#include "filters/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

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
  auto keep = [&](const PointT& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
           p.z >= config.min_depth_m && p.z <= config.max_depth_m;
  };
  auto cell = [&](float v) { return static_cast<std::int32_t>(std::floor(v * inv_leaf)); };

  // Pass 1: counts and the integer bounds of the kept points.
  std::int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX};
  std::int32_t hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (const PointT& p : input) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++result.points_finite;
    if (!keep(p)) continue;
    ++result.points_in_range;
    const std::int32_t c[3] = {cell(p.x), cell(p.y), cell(p.z)};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  if (result.points_in_range == 0) return result;
  const std::int64_t dx = std::int64_t(hi[0]) - lo[0] + 1;
  const std::int64_t dy = std::int64_t(hi[1]) - lo[1] + 1;
  const std::int64_t dz = std::int64_t(hi[2]) - lo[2] + 1;
  if (dx * dy * dz > std::int64_t(INT32_MAX)) {
    result.error = "voxel leaf size too small for the cloud's extent (voxel index would overflow)";
    return result;
  }

  // Pass 2: PCL's linear keys, (i - min_i) + (j - min_j)·dx + (k - min_k)·dx·dy.
  items_.resize(result.points_in_range);
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < input.size(); ++i) {
    const PointT& p = input[i];
    if (!keep(p)) continue;
    items_[n++] = {static_cast<std::uint32_t>((cell(p.x) - lo[0]) + (cell(p.y) - lo[1]) * dx +
                                              (cell(p.z) - lo[2]) * dx * dy),
                   i};
  }

  // LSD radix sort on 16-bit digits; stable, so points of one voxel stay in input order.
  const auto max_key = static_cast<std::uint32_t>(dx * dy * dz - 1);
  buffer_.resize(items_.size());
  count_.resize(1u << 16);
  for (int shift = 0; shift < 32; shift += 16) {
    if (shift > 0 && (max_key >> shift) == 0) break;
    std::fill(count_.begin(), count_.end(), 0u);
    for (const auto& it : items_) ++count_[(it.key >> shift) & 0xFFFFu];
    std::uint32_t sum = 0;
    for (auto& c : count_) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (const auto& it : items_) buffer_[count_[(it.key >> shift) & 0xFFFFu]++] = it;
    items_.swap(buffer_);
  }

  // Pass 3: one centroid per run of equal keys (pcl::CentroidPoint: float sums, truncated colour).
  result.cloud.reserve(items_.size() / 4 + 1);
  for (std::size_t begin = 0; begin < items_.size();) {
    std::size_t end = begin + 1;
    while (end < items_.size() && items_[end].key == items_[begin].key) ++end;
    float sx = 0, sy = 0, sz = 0, sr = 0, sg = 0, sb = 0, sa = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const PointT& p = input[items_[k].point];
      sx += p.x;
      sy += p.y;
      sz += p.z;
      sr += p.r;
      sg += p.g;
      sb += p.b;
      sa += p.a;
    }
    const auto cnt = static_cast<float>(end - begin);
    PointT out;
    out.x = sx / cnt;
    out.y = sy / cnt;
    out.z = sz / cnt;
    out.r = static_cast<std::uint8_t>(sr / cnt);
    out.g = static_cast<std::uint8_t>(sg / cnt);
    out.b = static_cast<std::uint8_t>(sb / cnt);
    out.a = static_cast<std::uint8_t>(sa / cnt);
    result.cloud.push_back(out);
    begin = end;
  }
  return result;
}

}  // namespace pptrack
