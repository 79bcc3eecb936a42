#include "pipeline/people_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "people/euclidean_clustering.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {
namespace {

/// True when the image's top edge cuts the candidate: one of its points projects within a voxel's
/// size (at its depth) of row 0, so what lies above it was outside the view.
bool CutByTopEdge(const Cloud& cloud, const PersonCandidate& p, const CameraIntrinsics& K,
                  float leaf_m) {
  for (int i : p.indices) {
    const Eigen::Vector3f q = cloud[i].getVector3fMap();
    if (!(q.z() > 0.1f)) continue;
    if (K.Project(q).y() <= K.fy * leaf_m / q.z() + 2.0f) return true;
  }
  return false;
}

/// An occluder is at least this much nearer than what it hides [m] (a hand on a person's head is
/// not; someone between the camera and the wall 2 m behind is).
constexpr float kOccluderGapM = 0.5f;

/// True when a nearer surface hides the candidate's head: along most of its outline's top (the
/// highest of its top-eighth points in each image column) the organized cloud one voxel (+2 px)
/// above is at least `gap_m` nearer. Its top is then the occluder's edge, not a head (a strip of
/// wall seen between a person's arm and body, 2 m behind her, scored like her): HOG's score on
/// its box is the occluder's.
bool HeadHidden(const Frame& frame, const Cloud& voxels, const GroundPlane& ground,
                const PersonCandidate& p, float leaf_m, float gap_m) {
  const Cloud& full = *frame.cloud;
  if (!full.isOrganized() || int(full.width) != frame.intrinsics.width ||
      int(full.height) != frame.intrinsics.height)
    return false;
  const float head_floor = p.height_m - p.height_m / 8.0f;
  struct Top {
    int u;
    float v;
    Eigen::Vector3f point;
  };
  std::vector<Top> top;  // the highest head point of each image column
  for (int i : p.indices) {
    const Eigen::Vector3f q = voxels[i].getVector3fMap();
    if (!(q.z() > 0.1f) || ground.HeightOf(q) < head_floor) continue;
    const Eigen::Vector2f px = frame.intrinsics.Project(q);
    const int u = int(std::lround(px.x()));
    auto it = std::find_if(top.begin(), top.end(), [u](const Top& t) { return t.u == u; });
    if (it == top.end())
      top.push_back({u, px.y(), q});
    else if (px.y() < it->v)
      *it = {u, px.y(), q};
  }
  int hidden = 0;
  for (const Top& t : top) {
    const float z = t.point.z();
    const int v = int(std::lround(t.v - (frame.intrinsics.fy * leaf_m / z + 2.0f)));
    if (t.u < 0 || v < 0 || t.u >= int(full.width) || v >= int(full.height)) continue;
    const float z_above = full.at(t.u, v).z;
    if (std::isfinite(z_above) && z_above < z - gap_m) ++hidden;
  }
  return !top.empty() && 2 * hidden > int(top.size());
}

/// A partial view as a person: the part at least partial_min_height high of the whole cluster
/// it came from (a person near the robot is often one cluster with the table they pass, which is
/// lower; a wall cut by the image's top edge splits into head-like strips, but its cluster is
/// wide) must be person-wide; the candidate is then its points under that part's footprint, grown
/// by 0.1 m. False when it is not person-sized.
bool AsPartialPerson(const Cloud& cloud, const GroundPlane& ground, const SubclusterConfig& cfg,
                     const std::vector<int>& cluster, PersonCandidate* p) {
  const Eigen::Vector3f n = ground.Normal();
  const Eigen::Vector3f across = (Eigen::Vector3f::UnitX() - n.x() * n).normalized();
  const Eigen::Vector3f along = n.cross(across);
  Eigen::Vector2f lo(1e30f, 1e30f), hi(-1e30f, -1e30f);
  for (int i : cluster) {
    const Eigen::Vector3f q = cloud[i].getVector3fMap();
    if (ground.HeightOf(q) < cfg.partial_min_height_m) continue;
    const Eigen::Vector2f xy(across.dot(q), along.dot(q));
    lo = lo.cwiseMin(xy), hi = hi.cwiseMax(xy);
  }
  if (!(hi.x() - lo.x() <= cfg.partial_max_width_m)) return false;
  const float margin = 0.1f;
  std::vector<int> under;
  for (int i : p->indices) {
    const Eigen::Vector3f q = cloud[i].getVector3fMap();
    const Eigen::Vector2f xy(across.dot(q), along.dot(q));
    if ((xy.array() >= lo.array() - margin).all() && (xy.array() <= hi.array() + margin).all())
      under.push_back(i);
  }
  if (int(under.size()) <= cfg.min_points) return false;
  *p = MakeCandidate(cloud, std::move(under), ground);
  p->partial = true;
  return true;
}

// Where the ground search's up came from.
enum class UpSource { kCameraAxis, kPose, kGiven };

/// The second search when up is the camera's own axis: a camera pitched down up to
/// pitched_max_tilt_deg and rolled at most pitched_max_roll_deg, whose floor has nothing under
/// it. Walls and ceilings cannot pass: a wall in view of a camera level or pitched down, its
/// normal turned towards the camera, leans away from the camera's up (ahead) or lies across it
/// (beside, rolled 90 deg); a ceiling's normal points down. Not found when off.
GroundEstimate PitchedGroundSearch(const Cloud& cloud, const GroundConfig& config) {
  if (!(config.pitched_max_tilt_deg > config.max_tilt_deg)) return {};
  GroundConfig pitched = config;
  pitched.max_tilt_deg = config.pitched_max_tilt_deg;
  pitched.max_roll_deg = std::min(config.max_roll_deg, config.pitched_max_roll_deg);
  GroundEstimate est = EstimateGroundRansac(cloud, pitched);
  if (!est.floor_like) est.found = false;
  return est;
}

/// What the automatic search tried, and what to give instead. The plane it would take with any
/// tilt is named: a camera pitched up sees a wall ahead as tilted as a camera pitched down sees
/// its floor, which only the user (or a pose, an IMU) can tell apart.
std::string NoGroundError(const Cloud& cloud, const GroundConfig& config, UpSource up) {
  const char* up_name = up == UpSource::kGiven  ? "the given up (--camera-up)"
                        : up == UpSource::kPose ? "the pose's up (world z)"
                                                : "the camera's up axis (-y)";
  char text[500];
  std::snprintf(text, sizeof text,
                "no ground plane found: no plane within %g deg of %s has %d "
                "inliers (%g m band) and nothing under it, in %d-%d RANSAC hypotheses",
                double(config.max_tilt_deg), up_name, config.min_inliers,
                double(config.inlier_band_m), config.ransac_iterations,
                config.MaxRansacIterations());
  std::string error = text;
  if (up == UpSource::kCameraAxis && config.pitched_max_tilt_deg > config.max_tilt_deg) {
    std::snprintf(text, sizeof text,
                  ", nor one within %g deg of it rolled at most %g deg (a camera pitched down) "
                  "with nothing under it",
                  double(config.pitched_max_tilt_deg), double(config.pitched_max_roll_deg));
    error += text;
  }
  GroundConfig any_tilt = config;
  any_tilt.max_tilt_deg = 89.0f;
  const GroundEstimate wide = config.max_tilt_deg < any_tilt.max_tilt_deg
                                  ? EstimateGroundRansac(cloud, any_tilt)
                                  : GroundEstimate{};
  if (wide.found) {
    const float tilt =
        std::acos(std::clamp(wide.plane.Normal().dot(config.camera_up.normalized()), -1.0f, 1.0f)) *
        180.0f / float(M_PI);
    std::snprintf(
        text, sizeof text,
        "; allowing any tilt it finds a plane tilted %.0f deg, %.2f m from the camera: if "
        "that is the floor (a camera pitched that much), give --ground-max-tilt %.0f",
        double(tilt), double(wide.plane.coeffs[3]),
        double(std::min(90.0f, std::ceil(tilt + 10.0f))));
    error += text;
  }
  if (up == UpSource::kCameraAxis)
    error +=
        "; a pitched camera: give --camera-up x,y,z (up in the camera frame, y down: "
        "0,-0.71,-0.71 for 45 deg down) or a pose";
  return error + "; or give the plane with --ground a,b,c,d";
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
  anchor_.reset();
  GroundPlane p;
  if (config_.ground_coeffs && GroundPlane::FromCoefficients(*config_.ground_coeffs, &p))
    ground_ = anchor_ = p;
}

DetectionResult PeopleDetector::Detect(const Frame& frame) {
  DetectionResult r;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> above;
  r.ok = Filter(frame, &r) && RemoveGround(frame, &r, &above);
  if (r.ok) {
    const std::vector<std::vector<int>> clusters = Cluster(above, &r);
    Confirm(frame, clusters, Subcluster(frame, clusters, &r), &r);
  }
  // Also for a frame that failed: its time is detection's, not tracking's (the returned copy
  // was made before a scoped timer wrote it).
  r.times.total_ms = MsSince(t0);
  return r;
}

// Voxel grid and range crop.
bool PeopleDetector::Filter(const Frame& frame, DetectionResult* r) {
  r->points_in = frame.cloud ? frame.cloud->size() : 0;
  if (!frame.cloud || frame.cloud->empty()) {
    r->error = "empty cloud";
    return false;
  }
  VoxelGridResult voxel;
  {
    const ScopedTimer timer(&r->times.voxel_ms);
    voxel = voxel_grid_->Filter(*frame.cloud);
  }
  if (!voxel.error.empty()) {
    r->error = voxel.error;
    return false;
  }
  r->filtered = pcl::make_shared<Cloud>(std::move(voxel.cloud));
  r->points_filtered = r->filtered->size();
  if (r->filtered->empty() &&
      std::none_of(frame.cloud->begin(), frame.cloud->end(), [](const PointT& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      })) {  // a blinded sensor is a failed frame; points only out of range are an empty view
    r->error = "no finite point (all " + std::to_string(frame.cloud->size()) + " points are NaN)";
    return false;
  }
  return true;
}

// The ground plane (estimated once, then carried and refit), and the points above it.
bool PeopleDetector::RemoveGround(const Frame& frame, DetectionResult* r, std::vector<int>* above) {
  const ScopedTimer timer(&r->times.ground_ms);
  const Cloud& cloud = *r->filtered;
  if (!ground_) {
    // The tilt prior's up: the user's, else the world's z (the tracking's up) as the frame's
    // pose sees it, so a camera with a pose finds its floor at any pitch.
    GroundConfig search = config_.ground;
    UpSource up = UpSource::kCameraAxis;
    if (config_.camera_up) {
      search.camera_up = config_.camera_up->normalized(), up = UpSource::kGiven;
    } else if (frame.T_world_camera) {
      search.camera_up = frame.T_world_camera->linear().transpose() * Eigen::Vector3f::UnitZ();
      up = UpSource::kPose;
    }
    GroundEstimate est = EstimateGroundRansac(cloud, search);
    if (!est.found && up == UpSource::kCameraAxis) est = PitchedGroundSearch(cloud, search);
    if (!est.found) {
      r->error = NoGroundError(cloud, search, up);
      return false;
    }
    ground_ = anchor_ = est.plane;
  }
  // Ground removed with the previous plane, then the plane refit on its inliers (PCL's order).
  *above = AboveGroundIndices(cloud, *ground_, config_.ground.inlier_band_m);
  const GroundEstimate refit = RefitGround(cloud, *ground_, config_.ground, &*anchor_);
  ground_ = refit.plane;
  r->ground = *ground_;
  r->ground_refit = refit.found;
  r->points_above_ground = above->size();
  return true;
}

// Euclidean clustering of the points above the ground.
std::vector<std::vector<int>> PeopleDetector::Cluster(const std::vector<int>& above,
                                                      DetectionResult* r) {
  const ScopedTimer timer(&r->times.cluster_ms);
  auto clusters = EuclideanClusters(*r->filtered, above, config_.cluster);
  r->clusters = int(clusters.size());
  return clusters;
}

bool PeopleDetector::TakePartial(const Frame& frame, const std::vector<std::vector<int>>& clusters,
                                 PersonCandidate& p, DetectionResult* r) {
  const Cloud& cloud = *r->filtered;
  if (!config_.person.partial_views || p.indices.empty() || cluster_of_[p.indices[0]] < 0 ||
      p.height_m < config_.person.partial_min_height_m)
    return false;
  if (!CutByTopEdge(cloud, p, frame.intrinsics, config_.voxel.leaf_size_m) ||
      !AsPartialPerson(cloud, *ground_, config_.person, clusters[cluster_of_[p.indices[0]]], &p))
    return false;
  ProjectCandidate(frame.intrinsics, &p);
  r->partial.push_back(std::move(p));
  return true;
}

// Head sub-clustering into person candidates, projected into the image; the low ones that the
// top edge cuts are partial views.
std::vector<PersonCandidate> PeopleDetector::Subcluster(
    const Frame& frame, const std::vector<std::vector<int>>& clusters, DetectionResult* r) {
  const ScopedTimer timer(&r->times.subcluster_ms);
  const Cloud& cloud = *r->filtered;
  SubclusterResult sub = SubclusterPeople(cloud, clusters, *ground_, config_.person);
  for (auto& p : sub.people) ProjectCandidate(frame.intrinsics, &p);
  // A person nearer than the camera can see whole (at 0.8 m a camera 1 m up sees 0.7–1.3 m of
  // them): a cluster the top edge cuts. HOG cannot confirm such a view, so it is reported apart,
  // as partial; the tracker lets it update someone already tracked, and start a track only
  // on someone who walks.
  // The Euclidean cluster each point belongs to, for the partial views' width test.
  if (config_.person.partial_views) {
    cluster_of_.assign(cloud.size(), -1);
    for (std::size_t c = 0; c < clusters.size(); ++c)
      for (int i : clusters[c]) cluster_of_[i] = int(c);
  }
  // Seen whole but lower than a standing adult: someone crouching, bent over, or a child, with
  // shoulders' width under the top. Only HOG can tell them from a chair or a cabinet, so without
  // it they are not candidates.
  const bool hog = HogApplies(frame);
  for (auto& p : sub.low) {
    if (TakePartial(frame, clusters, p, r)) continue;
    if (hog && p.height_m >= config_.person.low_min_height_m &&
        p.height_m < config_.person.min_height_m && p.width_m <= config_.person.max_width_m &&
        p.shoulder_width_m >= kMinShoulderWidthM) {
      ProjectCandidate(frame.intrinsics, &p);
      p.low = true;
      sub.people.push_back(std::move(p));
    }
  }
  return std::move(sub.people);
}

// HOG confirmation on the image patches the candidates project to (Eq. 18).
void PeopleDetector::Confirm(const Frame& frame, const std::vector<std::vector<int>>& clusters,
                             std::vector<PersonCandidate> people, DetectionResult* r) {
  const ScopedTimer timer(&r->times.hog_ms);
  r->hog_applied = HogApplies(frame);
  const std::vector<double> scores =
      r->hog_applied ? hog_->ScoreAll(frame.image, people) : std::vector<double>();
  for (std::size_t i = 0; i < people.size(); ++i) {
    PersonCandidate& p = people[i];
    if (r->hog_applied) {
      p.confidence = scores[i];
      p.rho_hog = HogSimilarity(p.confidence, bounds_);  // Eq. (18)
      if (p.low) {
        // Lower than a standing adult: the SVM's own boundary, or a standing person's profile.
        // One that fails is furniture as far as anyone can tell: neither a person nor rejected.
        if (!(p.confidence > min_confidence_) ||
            !(p.confidence >= config_.low_min_confidence || HasStandingProfile(p)))
          continue;
      } else if (!(p.confidence > min_confidence_)) {
        if (!TakePartial(frame, clusters, p, r)) r->rejected.push_back(std::move(p));
        continue;
      }
    }
    if (r->hog_applied &&
        HeadHidden(frame, *r->filtered, *ground_, p, config_.voxel.leaf_size_m, kOccluderGapM)) {
      r->rejected.push_back(std::move(p));
      continue;
    }
    r->people.push_back(std::move(p));
  }
}

}  // namespace pptrack
