// `pptrack bench scenarios`: the experiment of robot-person-tracking.txt Table 2 on the simulator —
// pptrack's joint likelihood, a motion-only particle filter, and OpenCV's CamShift.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <thread>

#include "pipeline/report/mot_eval.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/run.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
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

/// Per frame: is the target visible, and does a method hold it?
struct Timeline {
  std::vector<char> visible, held;
};

/// Success as the issue defines it: the target held in ≥ 95 % of the frames in which it is
/// visible, and re-acquired within 2 s of (re)appearing — frames before a (re)acquisition inside
/// that grace are not counted.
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

bool Holds(const TrackerFrame& f, const GroundTruth& target) {
  for (const auto& t : f.tracks)
    if (t.is_target && (t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded))
      return (t.x.head<2>() - target.position).norm() <= 0.5f;
  return false;
}

struct Args {
  int trials = 30;
  std::string scenarios = "normal,lighting,occlusion,interference,loss";
  bool crowd = true;
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
};

/// One trial: did each method succeed, and what fraction of the visible frames did it hold?
struct TrialResult {
  std::array<bool, 3> ok{};
  std::array<double, 3> held{};
  std::string error;
};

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

TrialResult RunTrial(const std::string& name, std::uint32_t seed) {
  TrialResult out;
  TrialTally tally;
  double fps = 30;
  if (!RunWithBaseline(name, seed, &tally, &fps, &out.error)) return out;
  for (int m = 0; m < 3; ++m) out.ok[m] = Succeeded(tally.timelines[m], fps, &out.held[m]);
  return out;
}

int Run(const Args& a) {
  std::vector<std::string> names;
  std::stringstream ss(a.scenarios);
  for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  for (const std::string& n : names) {  // fail before hours of work, not after
    Scenario probe;
    std::string error;
    if (!MakeScenario(n, 1, &probe, &error)) {
      std::cerr << "pptrack bench scenarios: " << error << "\n";
      return 2;
    }
  }
  const char* methods[] = {"joint likelihood (pptrack)", "particle filter, motion only",
                           "CamShift"};
  std::map<std::string, std::array<int, 3>> wins;
  std::map<std::string, std::array<double, 3>> held_sum;
  std::map<std::string, std::array<std::string, 3>> failed;  // the seeds each method failed
  const auto start = std::chrono::steady_clock::now();
  // Trials are independent: a pool of `jobs` threads takes them in order.
  std::vector<std::pair<std::string, int>> work;
  for (const std::string& name : names)
    for (int trial = 1; trial <= a.trials; ++trial) work.emplace_back(name, trial);
  std::vector<TrialResult> results(work.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < work.size();) {
      results[i] = RunTrial(work[i].first, std::uint32_t(work[i].second));
      std::lock_guard<std::mutex> lock(print);
      std::cerr << "\rtrial " << ++done << "/" << work.size() << std::flush;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, a.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (std::size_t i = 0; i < work.size(); ++i) {
    const TrialResult& r = results[i];
    if (!r.error.empty()) {
      std::cerr << "\npptrack bench scenarios: " << r.error << "\n";
      return 2;
    }
    for (int m = 0; m < 3; ++m) {
      wins[work[i].first][m] += r.ok[m];
      held_sum[work[i].first][m] += r.held[m];
      if (!r.ok[m]) failed[work[i].first][m] += " " + std::to_string(work[i].second);
    }
  }
  std::cerr << "\n";
  // The paper's Table 2 (successes of 30): ours, particle filter, CamShift; −1 = not reported.
  const std::map<std::string, std::array<int, 3>> paper = {{"normal", {30, 25, 22}},
                                                           {"lighting", {30, 11, -1}},
                                                           {"occlusion", {28, 20, -1}},
                                                           {"interference", {30, 21, 23}},
                                                           {"loss", {26, 19, -1}}};
  std::printf(
      "successful trials of %d (target held >= 95 %% of its visible frames, re-acquired "
      "within 2 s); paper's Table 2 (of 30) in brackets\n",
      a.trials);
  std::printf("  %-14s", "scenario");
  for (const char* m : methods) std::printf(" %30s", m);
  std::printf("\n");
  for (const std::string& name : names) {
    std::printf("  %-14s", name.c_str());
    for (int m = 0; m < 3; ++m) {
      char cell[64];
      const auto p = paper.count(name) ? paper.at(name)[m] : -1;
      std::snprintf(cell, sizeof(cell), "%d (%s) held %.0f%%", wins[name][m],
                    p < 0 ? "-" : std::to_string(p).c_str(), 100 * held_sum[name][m] / a.trials);
      std::printf(" %30s", cell);
    }
    std::printf("\n");
  }
  for (const std::string& name : names)
    for (int m = 0; m < 3; ++m)
      if (!failed[name][m].empty())
        std::printf("  %s, %s failed seeds:%s\n", name.c_str(), methods[m],
                    failed[name][m].c_str());
  if (a.crowd) {  // MOTA / IDF1 on the crowd, seed 1
    std::string error;
    MotTally mot;
    double fps = 30;
    if (!RunWithBaseline("crowd", 1, &mot, &fps, &error)) {
      std::cerr << "pptrack bench scenarios: " << error << "\n";
      return 2;
    }
    for (int m = 0; m < 2; ++m)
      std::printf("crowd, %s: %s\n", methods[m],
                  EvaluateMot(mot.gt, mot.hyp[m], 0.5f).BriefReport().c_str());
  }
  std::printf("(%.0f s)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

void AddScenariosBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = bench->add_subcommand(
      "scenarios", "The paper's Table 2 on the simulator: joint likelihood vs baselines");
  cmd->add_option("--trials", args->trials, "seeds per scenario")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scenarios", args->scenarios, "comma-separated")->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "trials run at once (threads)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("!--no-crowd", args->crowd, "skip MOTA / IDF1 on the crowd");
  cmd->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace pptrack::cli
