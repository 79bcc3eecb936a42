#include "pipeline/bench/tracker_bench.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "people/tracker.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {

double ResidentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096.0 / (1024.0 * 1024.0);
}

TrackerBenchFigures MeasureTrackerUpdates(int people, int particles, int frames) {
  TrackerConfig cfg;
  cfg.filter.particles = particles;
  Tracker tracker(cfg);
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  // People walking in circles of their own, far enough apart to stay distinct.
  std::vector<TrackDetection> dets(static_cast<std::size_t>(people));
  for (int i = 0; i < people; ++i) {
    ColorHistogram h;
    h.bins[std::size_t(i % ColorHistogram::kBins)] = 1;
    h.mass = 1;
    dets[std::size_t(i)].color = h;
    dets[std::size_t(i)].rho_hog = 0.7;
  }
  const Tracker::Probe no = [](const Eigen::Vector2f&) { return false; };
  const Tracker::Probe yes = [](const Eigen::Vector2f&) { return true; };
  std::vector<double> ms;
  TrackerBenchFigures f;
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0;
    for (int i = 0; i < people; ++i) {
      const float phase = float(t) * 0.3f + i;
      dets[std::size_t(i)].position = {2.0f * i + std::cos(phase) + noise(rng),
                                       std::sin(phase) + noise(rng)};
    }
    const auto t0 = std::chrono::steady_clock::now();
    const TrackerFrame tf = tracker.Update(t, dets, no, yes);
    ms.push_back(MsSince(t0));
    f.live_tracks = tf.tracks.size();
    if (k == 1000) f.rss_mb_at_1000 = ResidentMb();
  }
  std::sort(ms.begin(), ms.end());
  if (!ms.empty()) {
    f.median_ms = ms[ms.size() / 2];
    f.p99_ms = ms[ms.size() * 99 / 100];
  }
  f.rss_mb_end = ResidentMb();
  return f;
}

SoakSampler::SoakSampler(int every, int last_frame, int reference,
                         std::function<void(const SoakSample&)> on_sample)
    : every_(every),
      last_frame_(last_frame),
      reference_(reference),
      on_sample_(std::move(on_sample)) {}

bool SoakSampler::Add(const RunFrame& rf, std::string*) {
  const Frame& f = *rf.frame;
  const TrackingResult& r = *rf.result;
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
  last_ = now;
  window_ms_ += ms;
  total_ms += ms;
  ++window_;
  ++frames;
  SoakSample s;
  for (const TrackReport& tr : r.tracks.tracks)
    s.confirmed += tr.state == TrackState::kConfirmed || tr.state == TrackState::kOccluded;
  if (rf.truth) {
    s.present = int(rf.truth->size());
    for (const GroundTruth& g : *rf.truth) s.in_view += g.visible_fraction >= 0.25f;
  }
  s.live = int(r.tracks.tracks.size());
  max_live = std::max(max_live, s.live);
  max_excess = std::max(max_excess, s.live - s.present);
  present_max = std::max(present_max, s.present);
  s.rss_mb = ResidentMb();
  peak_mb = std::max(peak_mb, s.rss_mb);
  if (f.index + 1 == reference_) reference_mb = s.rss_mb;
  last_mb = s.rss_mb;
  if ((f.index + 1) % every_ == 0 || f.index + 1 == last_frame_) {
    s.frame = f.index + 1;
    s.t = f.stamp_s;
    s.ms_per_frame = window_ms_ / window_;
    on_sample_(s);
    window_ = 0;
    window_ms_ = 0;
  }
  return true;
}

}  // namespace pptrack
