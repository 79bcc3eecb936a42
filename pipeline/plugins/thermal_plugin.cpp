#include "pipeline/plugins/thermal_plugin.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "filters/validate.hpp"

namespace pptrack {

bool ThermalPluginConfig::IsValid(std::string* error) const {
  if (!tracker.IsValid(error) || !warm.IsValid(error)) return false;
  if (lock_on == LockOn::kPose && pose.empty())
    return Violation(error, "lock-on by pose needs a pose name");
  if (!(torso_fraction > 0.05f && torso_fraction <= 1))
    return Violation(error, "0.05 < torso_fraction <= 1");
  if (lost_frames < 1) return Violation(error, "lost_frames >= 1");
  return true;
}

ThermalPlugin::ThermalPlugin(const ThermalPluginConfig& config, const PoseModel* poses,
                             std::unique_ptr<CascadePeopleDetector> cascade)
    : config_(config), poses_(poses), cascade_(std::move(cascade)), tracker_(config.tracker) {}

bool ThermalPlugin::Lock(const cv::Mat& grey, const ImageBox& box, ImageResult* result,
                         std::string* error) {
  if (!tracker_.Init(grey, box, error)) return false;  // q̂ of the chosen person (§3.3)
  locked_ = true;
  lost_run_ = 0;
  ++lock_count_;
  result->state = "locked";
  ImageTrack t;
  t.id = lock_count_;
  t.box = box;
  result->tracks.push_back(t);
  return true;
}

bool ThermalPlugin::DoProcess(const ImageFrame& frame, ImageResult* result, std::string* error) {
  if (first_frame_ && !config_.IsValid(error)) return false;  // once: it does not change
  if (config_.lock_on == LockOn::kPose && (!poses_ || poses_->classes().empty())) {
    *error = "thermal: lock-on by pose needs a trained pose model";
    return false;
  }
  cv::Mat grey;
  if (frame.image.channels() == 3)
    cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = frame.image;
  const bool first = first_frame_;
  first_frame_ = false;
  if (locked_) {
    const MeanShiftResult r = tracker_.Track(grey);
    ImageTrack t;
    t.id = lock_count_;
    t.box = r.box;
    t.distance = r.distance;
    t.lost = r.lost;
    result->tracks.push_back(t);
    lost_run_ = r.lost ? lost_run_ + 1 : 0;
    result->state = r.lost ? "lost" : "tracking";
    if (lost_run_ >= config_.lost_frames) locked_ = false;  // search from the next frame on
    return true;
  }
  result->state = "searching";
  if (config_.lock_on == LockOn::kGivenBox) {
    if (first) return Lock(grey, config_.box, result, error);
    // Lost after a given start: find it again as the first person seen.
  }
  std::vector<ImageBox> found = DetectWarmRegions(grey, config_.warm);
  if (cascade_) {  // the cascade's boxes that no warm region already covers
    for (const ImageBox& c : cascade_->Detect(grey))
      if (std::none_of(found.begin(), found.end(),
                       [&](const ImageBox& w) { return IntersectionOverUnion(w, c) >= 0.5; }))
        found.push_back(c);
  }
  int chosen = -1;
  std::vector<cv::Point> chosen_contour;
  for (std::size_t i = 0; i < found.size(); ++i) {
    ImageDetection d;
    d.box = found[i];
    // The silhouette inside the box, a little padded (§3.2: thresholded, its outer contour).
    const float pad = 0.1f * std::max(d.box.width, d.box.height);
    const std::vector<cv::Point> contour = ExtractSilhouette(
        grey, {d.box.x - pad, d.box.y - pad, d.box.width + 2 * pad, d.box.height + 2 * pad});
    if (poses_ && !poses_->classes().empty()) {
      HuFeature h;
      if (ComputeHuFeature(contour, &h)) {
        const PoseMatch m = poses_->Classify(h);
        if (!m.name.empty()) d.label = m.name, d.score = m.distance;
      }
    }
    const bool wanted = config_.lock_on == LockOn::kPose ? d.label == config_.pose : true;
    if (chosen < 0 && wanted) chosen = int(i), chosen_contour = contour;
    result->detections.push_back(d);
  }
  if (chosen < 0) return true;
  // The tracker's box: head to feet, torso-wide, on the silhouette's centre of mass.
  const ImageBox& d = found[std::size_t(chosen)];
  float cx = d.cx();
  if (!chosen_contour.empty()) {
    const cv::Moments m = cv::moments(chosen_contour);
    if (m.m00 > 0) cx = float(m.m10 / m.m00);
  }
  const float w = config_.torso_fraction * d.height;
  return Lock(grey, {cx - w / 2, d.y, w, d.height}, result, error);
}

}  // namespace pptrack
