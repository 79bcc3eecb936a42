#include "pipeline/sim/real_people.hpp"

#include <cmath>
#include <unordered_set>

#include "pipeline/io/pcd_source.hpp"
#include "pipeline/people_detector.hpp"

namespace pptrack {
namespace {

std::int64_t VoxelKey(const Eigen::Vector3f& p, float inv) {
  const auto i = std::int64_t(std::floor(p.x() * inv)), j = std::int64_t(std::floor(p.y() * inv)),
             k = std::int64_t(std::floor(p.z() * inv));
  return (i & 0x1fffff) | ((j & 0x1fffff) << 21) | ((k & 0x1fffff) << 42);
}

}  // namespace

bool LoadRealPeople(const std::string& pcd_path,
                    std::vector<std::shared_ptr<const PointModel>>* models, std::string* error) {
  Frame f;
  if (!LoadPcdFrame(pcd_path, CameraIntrinsics{}, &f, error)) return false;
  if (!f.has_color) {
    *error = pcd_path + ": real people need colour";
    return false;
  }
  PipelineConfig cfg;  // defaults: automatic ground, OpenCV's HOG
  auto detector = PeopleDetector::Create(cfg, error);
  if (!detector) return false;
  const DetectionResult r = detector->Detect(f);
  if (!r.ok || r.people.empty()) {
    *error = pcd_path + ": no person found to cut out" + (r.ok ? "" : " (" + r.error + ")");
    return false;
  }
  const float inv = 1.0f / cfg.voxel.leaf_size_m;
  const GroundPlane& g = r.ground;
  const Eigen::Vector3f up = g.Normal();
  // Points just above the floor (the feet, which ground removal took away) go to the nearest
  // person's foot point within 0.45 m: a foot in mid-stride is that far from the head's.
  auto nearest_person = [&](const Eigen::Vector3f& q) {
    int best = -1;
    float best_d = 0.45f;
    for (std::size_t i = 0; i < r.people.size(); ++i) {
      const Eigen::Vector3f d = q - r.people[i].foot;
      const float horizontal = (d - up * up.dot(d)).norm();
      if (horizontal < best_d) best_d = horizontal, best = int(i);
    }
    return best;
  };
  std::vector<std::unordered_set<std::int64_t>> voxels(r.people.size());
  for (std::size_t i = 0; i < r.people.size(); ++i)
    for (int k : r.people[i].indices)
      voxels[i].insert(VoxelKey((*r.filtered)[k].getVector3fMap(), inv));
  std::vector<std::shared_ptr<PointModel>> built(r.people.size());
  std::vector<double> depth_sum(r.people.size(), 0.0);
  std::vector<Eigen::Vector3f> x_axis(r.people.size()), y_axis(r.people.size());
  for (std::size_t i = 0; i < r.people.size(); ++i) {
    built[i] = std::make_shared<PointModel>();
    // Person frame: origin at the foot, z up, x horizontal and away from the camera.
    const Eigen::Vector3f f = r.people[i].foot;
    x_axis[i] = (f - up * up.dot(f)).normalized();
    y_axis[i] = up.cross(x_axis[i]);
  }
  for (const PointT& p : *f.cloud) {
    const Eigen::Vector3f q = p.getVector3fMap();
    if (!q.allFinite()) continue;
    const float h = g.HeightOf(q);
    int owner = -1;
    if (h > 0.04f && h <= cfg.ground.inlier_band_m) {  // above 3 σ of floor noise at 3 m
      owner = nearest_person(q);
    } else {
      const std::int64_t key = VoxelKey(q, inv);
      for (std::size_t i = 0; i < voxels.size() && owner < 0; ++i)
        if (voxels[i].count(key)) owner = int(i);
    }
    if (owner < 0) continue;
    const Eigen::Vector3f rel = q - r.people[owner].foot;
    PointModel& m = *built[owner];
    m.points.push_back({rel.dot(x_axis[owner]), rel.dot(y_axis[owner]), h});
    m.colors.push_back({p.r, p.g, p.b});
    m.height_m = std::max(m.height_m, h);
    depth_sum[owner] += q.z();
  }
  models->clear();
  for (std::size_t i = 0; i < built.size(); ++i) {
    if (built[i]->points.size() < 100) continue;
    built[i]->spacing_m = float(depth_sum[i] / built[i]->points.size()) / f.intrinsics.fx;
    models->push_back(built[i]);
  }
  if (models->empty()) {
    *error = pcd_path + ": the people found are too small to cut out";
    return false;
  }
  return true;
}

}  // namespace pptrack
