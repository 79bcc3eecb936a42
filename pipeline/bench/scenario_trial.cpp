#include "pipeline/bench/scenario_trial.hpp"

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

/// Per frame of a trial: does each method (pptrack, the motion-only filter in `also`, CamShift
/// on the image) hold the target while it is visible?
class TrialTally final : public RunSink {
 public:
  bool Add(const RunFrame& f, std::string*) override {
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
    return true;
  }
  std::array<Timeline, 3> timelines;

 private:
  CamShiftBaseline camshift_;
};

/// The ground truth and both trackers' confirmed tracks of a run, for CLEAR MOT / IDF1.
class MotTally final : public RunSink {
 public:
  bool Add(const RunFrame& f, std::string*) override {
    const int k = f.frame->index;
    for (const auto& g : *f.truth)
      if (g.has_box && g.visible_fraction >= 0.25f) gt.push_back({k, g.id, g.position});
    const TrackerFrame* fs[2] = {&f.result->tracks, &f.result->also[0]};
    for (int m = 0; m < 2; ++m)
      for (const auto& t : fs[m]->tracks)
        if (t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded)
          hyp[m].push_back({k, t.id, t.x.head<2>()});
    return true;
  }
  std::vector<MotObject> gt, hyp[2];
};

/// Runs scenario `name` (seed) through pptrack with the motion-only filter beside it.
bool RunWithBaseline(const std::string& name, std::uint32_t seed, RunSink* tally, double* fps,
                     std::string* error) {
  SimOptions o;
  o.seed = seed;
  auto sim = Simulator::Create(name, o, error);
  if (!sim) return false;
  SimulatorSource source(std::move(sim));
  TrackingConfig cfg;
  auto joint = PeopleTracking::Create(cfg, error);
  if (!joint) return false;
  TrackerConfig motion_cfg = cfg.tracker;
  motion_cfg.use_appearance = false;
  Tracker motion(motion_cfg);
  RunOptions run;
  run.also = {&motion};
  RunTracking(source, *joint, nullptr, {tally}, run);
  *fps = source.simulator().scenario().fps;
  return true;
}

}  // namespace

TrialResult RunScenarioTrial(const std::string& name, std::uint32_t seed) {
  TrialResult out;
  TrialTally tally;
  double fps = 30;
  if (!RunWithBaseline(name, seed, &tally, &fps, &out.error)) return out;
  for (int m = 0; m < 3; ++m) out.ok[m] = Succeeded(tally.timelines[m], fps, &out.held[m]);
  return out;
}

bool RunMotTrial(const std::string& name, std::uint32_t seed, std::array<MotMetrics, 2>* results,
                 std::string* error) {
  MotTally mot;
  double fps = 30;
  if (!RunWithBaseline(name, seed, &mot, &fps, error)) return false;
  for (int m = 0; m < 2; ++m) (*results)[std::size_t(m)] = EvaluateMot(mot.gt, mot.hyp[m], 0.5f);
  return true;
}

}  // namespace pptrack
