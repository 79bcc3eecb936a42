#include "pipeline/bench/scenario_trial.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "pipeline/people_tracking.hpp"
#include "pipeline/run.hpp"
#include "pipeline/sim/simulator.hpp"

namespace pptrack {

bool Succeeded(const Timeline& tl, double fps, double* held_fraction) {
  const int grace = int(2.0 * fps), gap = int(0.5 * fps);
  int counted = 0, held = 0, unseen = gap;  // the start counts as an appearance
  int waiting = -1;                         // frames since (re)appearing, until held again
  bool ok = true;
  for (std::size_t k = 0; k < tl.visible.size(); ++k) {
    if (!tl.visible[k]) {
      ++unseen;
      continue;
    }
    if (unseen >= gap) waiting = 0;
    unseen = 0;
    if (waiting >= 0) {
      if (tl.held[k]) {
        waiting = -1;
      } else if (++waiting > grace) {
        ok = false;  // not re-acquired within 2 s
        waiting = -1;
      } else {
        continue;
      }
    }
    ++counted;
    held += tl.held[k];
  }
  *held_fraction = counted ? double(held) / counted : 0.0;
  return ok && *held_fraction >= 0.95;
}

namespace {

/// OpenCV's CamShift on the hue back-projection, started on the target's first ground-truth box.
class CamShiftBaseline {
 public:
  /// Returns the window it holds now (empty before it starts).
  cv::Rect Step(const RgbImage& image, const GroundTruth& target) {
    const cv::Mat rgb(image.height, image.width, CV_8UC3,
                      const_cast<std::uint8_t*>(image.rgb.data()));
    cv::Mat hsv, mask;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    cv::inRange(hsv, cv::Scalar(0, 40, 40), cv::Scalar(180, 255, 255), mask);
    const int channels[] = {0}, sizes[] = {30};
    const float range[] = {0, 180};
    const float* ranges[] = {range};
    if (!started_) {
      if (!target.has_box) return {};
      window_ =
          cv::Rect(target.u, target.v, target.w, target.h) & cv::Rect(0, 0, rgb.cols, rgb.rows);
      cv::Mat roi = hsv(window_), roi_mask = mask(window_);
      cv::calcHist(&roi, 1, channels, roi_mask, hist_, 1, sizes, ranges);
      cv::normalize(hist_, hist_, 0, 255, cv::NORM_MINMAX);
      started_ = true;
      return window_;
    }
    cv::Mat back;
    cv::calcBackProject(&hsv, 1, channels, hist_, back, ranges);
    back &= mask;
    if (window_.area() < 16) window_ = cv::Rect(0, 0, rgb.cols, rgb.rows);  // collapsed: look again
    cv::CamShift(back, window_,
                 cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1));
    window_ &= cv::Rect(0, 0, rgb.cols, rgb.rows);
    return window_;
  }

 private:
  bool started_ = false;
  cv::Rect window_;
  cv::Mat hist_;
};

bool Holds(const TrackerFrame& f, const GroundTruth& target) {
  for (const auto& t : f.tracks)
    if (t.is_target && (t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded))
      return (t.x.head<2>() - target.position).norm() <= 0.5f;
  return false;
}

/// The floor position of what an image window shows: the median of the organized cloud's points in
/// the window's central half, in the world frame. False without an organized cloud, a pose, or a
/// point.
bool WindowFloorPosition(const Frame& frame, const cv::Rect& w, Eigen::Vector2f* out) {
  const Cloud& cloud = *frame.cloud;
  if (!frame.T_world_camera || cloud.height <= 1 || w.area() <= 0) return false;
  std::vector<float> x, y, z;
  for (int v = w.y + w.height / 4; v < w.y + 3 * w.height / 4; ++v)
    for (int u = w.x + w.width / 4; u < w.x + 3 * w.width / 4; ++u) {
      if (u < 0 || v < 0 || u >= int(cloud.width) || v >= int(cloud.height)) continue;
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.z)) continue;
      x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
    }
  if (z.empty()) return false;
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const Eigen::Vector3f c(median(x), median(y), median(z));
  *out = (*frame.T_world_camera * c).head<2>();
  return true;
}

/// Per frame of a trial: does each method (pptrack, the motion-only filter in `also`, CamShift
/// on the image) hold the target while it is visible? And everyone's ground truth and each
/// method's hypotheses, for CLEAR MOT / IDF1 (CamShift: one hypothesis, the target, at the floor
/// position its window shows).
class TrialTally final : public RunSink {
 public:
  bool Add(const RunFrame& f, std::string*) override {
    const int k = f.frame->index;
    const GroundTruth& target = (*f.truth)[0];
    const TrackingResult& r = *f.result;
    const bool visible = target.has_box && target.visible_fraction >= 0.25f;
    const cv::Rect w = camshift_.Step(f.frame->image, target);
    const cv::Point c(w.x + w.width / 2, w.y + w.height / 2);
    const bool cam_held = w.area() > 0 && target.has_box && c.x >= target.u &&
                          c.x < target.u + target.w && c.y >= target.v && c.y < target.v + target.h;
    const bool held[3] = {Holds(r.tracks, target), Holds(r.also[0], target), cam_held};
    for (int m = 0; m < 3; ++m) {
      timelines[m].visible.push_back(visible);
      timelines[m].held.push_back(held[m]);
    }
    for (const auto& g : *f.truth) {
      MotObject o;
      if (GroundTruthObject(k, g.id, g.position, g.has_box ? g.visible_fraction : 0.0f, kMinVisible,
                            BelowVisible::kIgnore, &o))
        gt.push_back(o);
    }
    const TrackerFrame* fs[2] = {&r.tracks, &r.also[0]};
    for (int m = 0; m < 2; ++m)
      for (const auto& t : fs[m]->tracks)
        if (t.reported) hyp[m].push_back({k, t.id, t.x.head<2>()});
    Eigen::Vector2f p;
    if (WindowFloorPosition(*f.frame, w, &p)) hyp[2].push_back({k, 1, p});
    return true;
  }
  std::array<Timeline, 3> timelines;
  std::vector<MotObject> gt, hyp[3];

 private:
  CamShiftBaseline camshift_;
};

}  // namespace

TrialResult RunScenarioTrial(const std::string& spec, std::uint32_t seed) {
  TrialResult out;
  std::string name;
  SimOptions o;
  if (!ParseSimSpec("sim:" + spec, &name, &o, &out.error)) return out;
  o.seed = seed;
  auto sim = Simulator::Create(name, o, &out.error);
  if (!sim) return out;
  SimulatorSource source(std::move(sim));
  TrackingConfig cfg;
  auto joint = PeopleTracking::Create(cfg, &out.error);
  if (!joint) return out;
  TrackerConfig motion_cfg = cfg.tracker;
  motion_cfg.use_appearance = false;
  Tracker motion(motion_cfg);
  RunOptions run;
  run.also = {&motion};
  TrialTally tally;
  RunTracking(source, *joint, nullptr, {&tally}, run);
  const double fps = source.simulator().scenario().fps;
  for (int m = 0; m < 3; ++m) {
    out.ok[m] = Succeeded(tally.timelines[m], fps, &out.held[m]);
    out.mot[m] = EvaluateMot(tally.gt, tally.hyp[m], kMatchRadiusM);
  }
  return out;
}

}  // namespace pptrack
