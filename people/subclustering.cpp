#include "people/subclustering.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "filters/validate.hpp"

namespace pptrack {
namespace {

/// Orthonormal axes of the ground plane: `u` across the view, `w` = n × u (away from the camera).
struct GroundAxes {
  Eigen::Vector3f u, w;
  explicit GroundAxes(const GroundPlane& g) {
    const Eigen::Vector3f n = g.Normal();
    u = (Eigen::Vector3f::UnitX() - n.x() * n).normalized();
    w = n.cross(u);
  }
  Eigen::Vector2f Of(const Eigen::Vector3f& p) const { return {u.dot(p), w.dot(p)}; }
};

struct Head {
  Eigen::Vector2f ground_xy;
  float height;
};

/// Max-height map of one cluster over the ground plane, in bins of bin_size.
class HeightMap {
 public:
  HeightMap(const Cloud& cloud, const std::vector<int>& indices, const GroundPlane& ground,
            const GroundAxes& axes, float bin_size)
      : inv_(1.0f / bin_size), bin_(bin_size) {
    for (int idx : indices) {
      const Eigen::Vector3f p = cloud[idx].getVector3fMap();
      const Eigen::Vector2f xy = axes.Of(p);
      const float h = ground.HeightOf(p);
      Bin& b = bins_[Key(Cell(xy.x()), Cell(xy.y()))];
      if (h > b.height) b = {h, xy};
    }
  }
  /// Local maxima (no 8-neighbour higher) at least min_height high.
  std::vector<Head> Maxima(float min_height) const {
    std::vector<Head> out;
    for (const auto& [k, b] : bins_) {
      if (b.height < min_height) continue;
      const std::int64_t i = k >> 32, j = std::int32_t(k & 0xffffffff);
      if (Around(i, j) <= b.height) out.push_back({b.xy, b.height});
    }
    return out;
  }
  /// Topographic prominence test: flood from `peak` over bins at least `level` high (steps of up
  /// to two bins, so holes between sparse voxels do not cut a surface); true when the flood meets
  /// a bin higher than the peak, i.e. the peak is only a bump on a higher one.
  bool ReachesHigher(const Head& peak, float level) const {
    const std::int64_t i0 = Cell(peak.ground_xy.x()), j0 = Cell(peak.ground_xy.y());
    std::vector<std::int64_t> stack{Key(i0, j0)};
    std::unordered_map<std::int64_t, char> seen{{Key(i0, j0), 1}};
    while (!stack.empty()) {
      const std::int64_t k = stack.back();
      stack.pop_back();
      const std::int64_t i = k >> 32, j = std::int32_t(k & 0xffffffff);
      for (int di = -2; di <= 2; ++di) {
        for (int dj = -2; dj <= 2; ++dj) {
          const std::int64_t nk = Key(i + di, j + dj);
          const auto it = bins_.find(nk);
          if (it == bins_.end() || it->second.height < level || seen.count(nk)) continue;
          if (it->second.height > peak.height) return true;
          seen[nk] = 1;
          stack.push_back(nk);
        }
      }
    }
    return false;
  }

 private:
  struct Bin {
    float height = -1e30f;
    Eigen::Vector2f xy{0, 0};
  };
  // Shifted as unsigned: a left shift of a negative cell index is undefined (UBSan found it).
  static std::int64_t Key(std::int64_t i, std::int64_t j) {
    return std::int64_t((std::uint64_t(i) << 32) ^ (std::uint64_t(j) & 0xffffffffu));
  }
  std::int64_t Cell(float v) const { return std::int64_t(std::floor(v * inv_)); }
  float HeightAt(std::int64_t i, std::int64_t j) const {
    const auto it = bins_.find(Key(i, j));
    return it == bins_.end() ? 0.0f : it->second.height;  // empty bin: floor level
  }
  /// Highest of the 8 neighbours.
  float Around(std::int64_t i, std::int64_t j) const {
    float h = 0.0f;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        if (di || dj) h = std::max(h, HeightAt(i + di, j + dj));
    return h;
  }

  float inv_, bin_;
  std::unordered_map<std::int64_t, Bin> bins_;
};

/// Heads of one cluster (Munaro et al. 2012, with a 2-D map so that people one behind the other
/// split too): local maxima of the height map above min_height, highest first; a lower one is a
/// head of its own only if it is heads_min_distance from every higher head and prominent: every
/// way over the map from it to higher ground dips by head_prominence_m (an arm or a shoulder
/// does not; two heads do).
std::vector<Head> FindHeads(const Cloud& cloud, const std::vector<int>& indices,
                            const GroundPlane& ground, const GroundAxes& axes,
                            const SubclusterConfig& cfg) {
  const HeightMap map(cloud, indices, ground, axes, cfg.bin_size_m);
  std::vector<Head> maxima = map.Maxima(cfg.min_height_m);
  std::sort(maxima.begin(), maxima.end(), [](const Head& a, const Head& b) {
    if (a.height != b.height) return a.height > b.height;
    if (a.ground_xy.x() != b.ground_xy.x()) return a.ground_xy.x() < b.ground_xy.x();
    return a.ground_xy.y() < b.ground_xy.y();
  });
  std::vector<Head> heads;
  for (const Head& m : maxima) {
    bool own = heads.empty() || !map.ReachesHigher(m, m.height - cfg.head_prominence_m);
    for (const Head& h : heads) {
      if ((h.ground_xy - m.ground_xy).norm() < cfg.heads_min_distance_m) own = false;
    }
    if (own) heads.push_back(m);
  }
  return heads;
}

}  // namespace

bool SubclusterConfig::IsValid(std::string* error) const {
  if (!(min_height_m > 0.0f)) return Violation(error, "person min_height_m > 0");
  if (!(max_height_m > min_height_m)) return Violation(error, "person max_height_m > min_height_m");
  if (!(min_width_m >= 0.0f)) return Violation(error, "person min_width_m >= 0");
  if (!(max_width_m > min_width_m)) return Violation(error, "person max_width_m > min_width_m");
  if (!(heads_min_distance_m > 0.0f)) return Violation(error, "person heads_min_distance_m > 0");
  if (!(merge_distance_m >= 0.0f)) return Violation(error, "person merge_distance_m >= 0");
  if (!(bin_size_m > 0.0f)) return Violation(error, "person bin_size_m > 0");
  if (!(head_prominence_m >= 0.0f)) return Violation(error, "person head_prominence_m >= 0");
  if (min_points < 0) return Violation(error, "person min_points >= 0");
  if (!(partial_min_height_m > 0.0f && partial_min_height_m <= min_height_m))
    return Violation(error, "0 < person partial_min_height_m <= min_height_m");
  if (!(partial_max_width_m >= min_width_m))
    return Violation(error, "person partial_max_width_m >= min_width_m");
  if (!(low_min_height_m > 0.0f)) return Violation(error, "person low_min_height_m > 0");
  return true;
}

SubclusterResult SubclusterPeople(const Cloud& cloud, const std::vector<std::vector<int>>& clusters,
                                  const GroundPlane& ground, const SubclusterConfig& cfg) {
  SubclusterResult result;
  result.clusters_in = int(clusters.size());
  const GroundAxes axes(ground);

  // Too tall for a person (walls, pillars): dropped before merging, as PCL does.
  std::vector<PersonCandidate> candidates;
  for (const auto& c : clusters) {
    PersonCandidate pc = MakeCandidate(cloud, c, ground);
    if (pc.height_m <= cfg.max_height_m) candidates.push_back(std::move(pc));
  }

  // Merge clusters whose head positions on the ground are close (a person cut in two).
  std::vector<PersonCandidate> merged;
  std::vector<char> used(candidates.size(), 0);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (used[i]) continue;
    used[i] = 1;
    std::vector<int> indices = candidates[i].indices;
    bool grew = false;
    for (std::size_t j = i + 1; j < candidates.size(); ++j) {
      if (used[j]) continue;
      const float d = (axes.Of(candidates[i].foot) - axes.Of(candidates[j].foot)).norm();
      if (d < cfg.merge_distance_m) {
        used[j] = 1;
        indices.insert(indices.end(), candidates[j].indices.begin(), candidates[j].indices.end());
        grew = true;
        ++result.merged;
      }
    }
    merged.push_back(grew ? MakeCandidate(cloud, std::move(indices), ground)
                          : std::move(candidates[i]));
  }

  // Split clusters that hold several heads.
  for (PersonCandidate& pc : merged) {
    if (pc.height_m <= cfg.min_height_m) {
      if (pc.height_m >= std::min(cfg.partial_min_height_m, cfg.low_min_height_m) &&
          pc.width_m >= cfg.min_width_m && int(pc.indices.size()) > cfg.min_points)
        result.low.push_back(std::move(pc));
      continue;
    }
    if (pc.height_m >= cfg.max_height_m) continue;
    std::vector<Head> heads;
    if (int(pc.indices.size()) > int(1.5f * cfg.min_points)) {
      heads = FindHeads(cloud, pc.indices, ground, axes, cfg);
    }
    if (heads.size() <= 1) {
      if (pc.width_m >= cfg.min_width_m && pc.width_m <= cfg.max_width_m)
        result.people.push_back(std::move(pc));
      continue;
    }
    ++result.split;
    std::vector<std::vector<int>> parts(heads.size());
    for (int idx : pc.indices) {
      const Eigen::Vector2f xy = axes.Of(cloud[idx].getVector3fMap());
      std::size_t best = 0;
      float best_d = 1e30f;
      for (std::size_t h = 0; h < heads.size(); ++h) {
        const float d = (heads[h].ground_xy - xy).squaredNorm();
        if (d < best_d) best_d = d, best = h;
      }
      parts[best].push_back(idx);
    }
    for (auto& part : parts) {
      if (int(part.size()) <= cfg.min_points) continue;
      PersonCandidate sub = MakeCandidate(cloud, std::move(part), ground);
      if (sub.height_m > cfg.min_height_m && sub.height_m < cfg.max_height_m &&
          sub.width_m >= cfg.min_width_m && sub.width_m <= cfg.max_width_m)
        result.people.push_back(std::move(sub));
    }
  }
  return result;
}

}  // namespace pptrack
