#include "people/person.hpp"

#include <algorithm>
#include <cmath>

namespace pptrack {

PersonCandidate MakeCandidate(const Cloud& cloud, std::vector<int> indices,
                              const GroundPlane& ground) {
  PersonCandidate c;
  c.indices = std::move(indices);
  if (c.indices.empty()) return c;
  const Eigen::Vector3f n = ground.Normal();
  // Horizontal axis of the view in the ground plane: camera x with the normal part removed.
  Eigen::Vector3f across = Eigen::Vector3f::UnitX() - n.x() * n;
  across.normalize();

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  float top_h = -1e30f, lo = 1e30f, hi = -1e30f;
  for (int i : c.indices) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    sum += p.cast<double>();
    top_h = std::max(top_h, ground.HeightOf(p));
    const float s = across.dot(p);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  c.centroid = (sum / double(c.indices.size())).cast<float>();
  c.height_m = top_h;
  c.width_m = hi - lo;

  // Head centroid: points in the top eighth of the height (Munaro et al. 2012; PCL PersonCluster).
  // In the same pass, the profile: the extents across the view of 0.1 m slices below the top.
  const float head_floor = top_h - top_h / 8.0f;
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
  int head_n = 0;
  constexpr int kSlices = 6;
  float slice_lo[kSlices], slice_hi[kSlices];
  std::fill_n(slice_lo, kSlices, 1e30f);
  std::fill_n(slice_hi, kSlices, -1e30f);
  float lowest = top_h;
  for (int i : c.indices) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    const float h = ground.HeightOf(p);
    if (h >= head_floor) {
      head += p.cast<double>();
      ++head_n;
    }
    lowest = std::min(lowest, h);
    const int k = int((top_h - h) * 10.0f);
    if (k >= kSlices) continue;
    const float s = across.dot(p);
    slice_lo[k] = std::min(slice_lo[k], s);
    slice_hi[k] = std::max(slice_hi[k], s);
  }
  auto extent = [&](int k) { return std::max(0.0f, slice_hi[k] - slice_lo[k]); };
  c.head_width_m = std::max(extent(0), extent(1));
  c.shoulder_width_m = std::max({extent(3), extent(4), extent(5)});
  c.lowest_m = lowest;
  c.head_centroid = head_n ? Eigen::Vector3f((head / head_n).cast<float>()) : c.centroid;
  c.foot = ground.Project(c.head_centroid);
  c.top = c.foot + n * c.height_m;
  return c;
}

bool HasStandingProfile(const PersonCandidate& p) {
  return p.lowest_m <= 0.5f && p.shoulder_width_m >= kMinShoulderWidthM &&
         p.head_width_m <= 0.7f * p.shoulder_width_m;
}

void ProjectCandidate(const CameraIntrinsics& intrinsics, PersonCandidate* person) {
  const Eigen::Vector3f middle = person->foot + 0.5f * (person->top - person->foot);
  person->top_px = intrinsics.Project(person->top);
  person->bottom_px = intrinsics.Project(person->foot);
  person->center_px = intrinsics.Project(middle);
  const float h = person->bottom_px.y() - person->top_px.y();
  person->box.height = h;
  person->box.width = h / 2.0f;
  person->box.x = person->center_px.x() - person->box.width / 2.0f;
  person->box.y = person->top_px.y();
}

}  // namespace pptrack
