#include "pipeline/people_tracking.hpp"

#include <algorithm>
#include <cmath>

#include "filters/validate.hpp"

namespace pptrack {

bool TrackingConfig::IsValid(std::string* error) const {
  if (!detection.IsValid(error) || !tracker.IsValid(error)) return false;
  if (!(occlusion_margin_m > 0)) return Violation(error, "occlusion_margin_m > 0");
  if (!(body_offset_m >= 0 && body_offset_m < 0.5f))
    return Violation(error, "0 <= body_offset_m < 0.5");
  if (!(probe_height_m > 0) || !(probe_min_depth_m >= 0))
    return Violation(error, "probe_height_m > 0, probe_min_depth_m >= 0");
  if (probe_window_half_px < 0 || probe_window_step_px < 1 || probe_min_pixels < 1)
    return Violation(error,
                     "probe_window_half_px >= 0, probe_window_step_px >= 1, probe_min_pixels >= 1");
  return true;
}

Eigen::Isometry3f FloorFrame(const GroundPlane& ground) {
  const Eigen::Vector3f up = ground.Normal();  // camera frame
  const Eigen::Vector3f forward = (Eigen::Vector3f::UnitZ() - up.z() * up).normalized();
  const Eigen::Vector3f left = up.cross(forward);
  Eigen::Matrix3f R_camera_world;  // columns: world axes in the camera frame
  R_camera_world << forward, left, up;
  Eigen::Isometry3f T_camera_world = Eigen::Isometry3f::Identity();
  T_camera_world.linear() = R_camera_world;
  T_camera_world.translation() = ground.Project(Eigen::Vector3f::Zero());  // world origin
  return T_camera_world.inverse();
}

bool TorsoInView(const TrackingConfig& config, const CameraIntrinsics& K,
                 const Eigen::Isometry3f& T_camera_world, const Eigen::Vector2f& xy) {
  const Eigen::Vector3f p = T_camera_world * Eigen::Vector3f(xy.x(), xy.y(), config.probe_height_m);
  const VoxelGridConfig& range = config.detection.voxel;
  if (p.z() < std::max(config.probe_min_depth_m, range.min_depth_m) || p.z() > range.max_depth_m)
    return false;
  const Eigen::Vector2f uv = K.Project(p);
  return uv.x() >= 0 && uv.y() >= 0 && uv.x() < K.width && uv.y() < K.height;
}

std::unique_ptr<PeopleTracking> PeopleTracking::Create(const TrackingConfig& config,
                                                       std::string* error) {
  if (!config.IsValid(error)) return nullptr;
  auto p = std::unique_ptr<PeopleTracking>(new PeopleTracking);
  p->config_ = config;
  p->config_.tracker.voxel_m = config.detection.voxel.leaf_size_m;
  p->detector_ = PeopleDetector::Create(config.detection, error);
  if (!p->detector_) return nullptr;
  p->tracker_ = std::make_unique<Tracker>(p->config_.tracker);
  return p;
}

TrackingResult PeopleTracking::Process(const Frame& frame, const std::vector<Tracker*>& also) {
  TrackingResult out;
  out.detection = detector_->Detect(frame);
  const Cloud* cloud = frame.cloud.get();
  const CameraIntrinsics& K = frame.intrinsics;
  const bool organized =
      cloud && cloud->height > 1 && int(cloud->width) == K.width && int(cloud->height) == K.height;
  if (frame.T_world_camera) {
    out.T_world_camera = *frame.T_world_camera;
  } else if (out.detection.ok) {
    if (!floor_frame_) floor_frame_ = FloorFrame(out.detection.ground);
    out.T_world_camera = *floor_frame_;
  } else if (floor_frame_) {
    out.T_world_camera = *floor_frame_;
  }
  const Eigen::Isometry3f T_camera_world = out.T_world_camera.inverse();

  // The per-pixel z of an organized cloud, read in place (a copy would read all of its 32-byte
  // points; the colour models and the probes read a small part).
  const float* const depth = organized ? &(*cloud)[0].z : nullptr;
  if (out.detection.ok) {
    std::vector<const PersonCandidate*> seen;
    for (const PersonCandidate& p : out.detection.people) seen.push_back(&p);
    for (const PersonCandidate& p : out.detection.partial) seen.push_back(&p);
    const std::size_t rejected_from = seen.size();
    if (config_.track_rejected)
      for (const PersonCandidate& p : out.detection.rejected) seen.push_back(&p);
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const PersonCandidate& p = *seen[k];
      TrackDetection d;
      d.partial = p.partial;
      d.low_confidence = k >= rejected_from;
      d.standing_profile = HasStandingProfile(p);
      const Eigen::Vector3f w = out.T_world_camera * p.foot;
      const Eigen::Vector2f ray = w.head<2>() - out.T_world_camera.translation().head<2>();
      d.position = w.head<2>();
      if (ray.norm() > 1e-3f) d.position += ray.normalized() * config_.body_offset_m;
      d.range_m = p.foot.norm();
      d.height_m = p.height_m;
      d.width_m = p.width_m;
      d.rho_hog = p.rho_hog;
      if (frame.has_color && !frame.image.empty())
        d.color = ComputeColorHistogram(frame.image, p.box, depth, p.centroid.z(),
                                        kColorDepthToleranceM, kPointStrideFloats);
      out.inputs.push_back(d);
    }
  }

  // Probes of the world: a floor point's torso projected into this frame.
  auto torso_in_camera = [&](const Eigen::Vector2f& xy) {
    return T_camera_world * Eigen::Vector3f(xy.x(), xy.y(), config_.probe_height_m);
  };
  const Tracker::Probe in_view = [&](const Eigen::Vector2f& xy) {
    return TorsoInView(config_, K, T_camera_world, xy);
  };
  const Tracker::Probe occluded = [&](const Eigen::Vector2f& xy) {
    if (!organized) return false;
    const Eigen::Vector3f p = torso_in_camera(xy);
    const Eigen::Vector2f uv = K.Project(p);
    std::vector<float> zs;
    const int half = config_.probe_window_half_px, step = config_.probe_window_step_px;
    for (int dv = -half; dv <= half; dv += step)
      for (int du = -half; du <= half; du += step) {
        const int u = int(uv.x()) + du, v = int(uv.y()) + dv;
        if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
        const float z = depth[(std::size_t(v) * K.width + u) * kPointStrideFloats];
        if (std::isfinite(z)) zs.push_back(z);
      }
    if (int(zs.size()) < config_.probe_min_pixels) return false;
    std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
    return zs[zs.size() / 2] < p.z() - config_.occlusion_margin_m;  // something stands in front
  };
  out.tracks = tracker_->Update(frame.stamp_s, out.inputs, occluded, in_view);
  for (Tracker* t : also)
    out.also.push_back(t->Update(frame.stamp_s, out.inputs, occluded, in_view));
  return out;
}

}  // namespace pptrack
