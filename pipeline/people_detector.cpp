#include "pipeline/people_detector.hpp"

#include <chrono>
#include <cmath>

#include "people/euclidean_clustering.hpp"

namespace pptrack {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

std::unique_ptr<PeopleDetector> PeopleDetector::Create(const PipelineConfig& config,
                                                       std::string* error) {
  if (!config.IsValid(error)) return nullptr;
  auto d = std::unique_ptr<PeopleDetector>(new PeopleDetector);
  d->config_ = config;
  d->voxel_grid_ = std::make_unique<VoxelGrid>(config.voxel);
  if (config.use_hog) {
    d->hog_ = HogClassifier::Create(config.hog, error);
    if (!d->hog_) return nullptr;
  }
  d->bounds_ = DefaultHogBounds(config.hog.kind);
  d->min_confidence_ =
      std::isnan(config.min_confidence) ? d->bounds_.min_confidence : config.min_confidence;
  d->ResetGround();
  return d;
}

void PeopleDetector::ResetGround() {
  ground_.reset();
  GroundPlane p;
  if (config_.ground_coeffs && GroundPlane::FromCoefficients(*config_.ground_coeffs, &p))
    ground_ = p;
}

DetectionResult PeopleDetector::Detect(const Frame& frame) {
  DetectionResult r;
  const auto t_start = Clock::now();
  r.points_in = frame.cloud ? frame.cloud->size() : 0;
  if (!frame.cloud || frame.cloud->empty()) {
    r.error = "empty cloud";
    return r;
  }

  auto t = Clock::now();
  VoxelGridResult voxel = voxel_grid_->Filter(*frame.cloud);
  r.times.voxel_ms = MsSince(t);
  if (!voxel.error.empty()) {
    r.error = voxel.error;
    return r;
  }
  r.filtered = pcl::make_shared<Cloud>(std::move(voxel.cloud));
  r.points_filtered = r.filtered->size();
  const Cloud& cloud = *r.filtered;

  t = Clock::now();
  if (!ground_) {
    const GroundEstimate est = EstimateGroundRansac(cloud, config_.ground);
    if (!est.found) {
      r.times.ground_ms = MsSince(t);
      r.error = "no ground plane found (no roughly horizontal plane with " +
                std::to_string(config_.ground.min_inliers) + " inliers; give --ground a,b,c,d)";
      return r;
    }
    ground_ = est.plane;
  }
  // Ground removed with the previous plane, then the plane refit on its inliers (PCL's order).
  const std::vector<int> above = AboveGroundIndices(cloud, *ground_, config_.ground.inlier_band_m);
  const GroundEstimate refit = RefitGround(cloud, *ground_, config_.ground);
  ground_ = refit.plane;
  r.ground = *ground_;
  r.ground_refit = refit.found;
  r.points_above_ground = above.size();
  r.times.ground_ms = MsSince(t);

  t = Clock::now();
  const auto clusters = EuclideanClusters(cloud, above, config_.cluster);
  r.clusters = int(clusters.size());
  r.times.cluster_ms = MsSince(t);

  t = Clock::now();
  SubclusterResult sub = SubclusterPeople(cloud, clusters, *ground_, config_.person);
  for (auto& p : sub.people) ProjectCandidate(frame.intrinsics, &p);
  r.times.subcluster_ms = MsSince(t);

  t = Clock::now();
  r.hog_applied = hog_ && frame.has_color && !frame.image.empty();
  const std::vector<double> scores =
      r.hog_applied ? hog_->ScoreAll(frame.image, sub.people) : std::vector<double>();
  for (std::size_t i = 0; i < sub.people.size(); ++i) {
    PersonCandidate& p = sub.people[i];
    if (r.hog_applied) {
      p.confidence = scores[i];
      p.rho_hog = HogSimilarity(p.confidence, bounds_);  // Eq. (18)
      if (!(p.confidence > min_confidence_)) {
        r.rejected.push_back(std::move(p));
        continue;
      }
    }
    r.people.push_back(std::move(p));
  }
  r.times.hog_ms = MsSince(t);
  r.times.total_ms = MsSince(t_start);
  r.ok = true;
  return r;
}

}  // namespace pptrack
