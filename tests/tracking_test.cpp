#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>

#include "people/color_histogram.hpp"
#include "people/hungarian.hpp"
#include "people/particle_filter.hpp"
#include "people/search.hpp"
#include "people/tracker.hpp"

namespace pptrack {
namespace {

TEST(ParticleFilter, ConvergesOnAConstantVelocityWalk) {
  ParticleFilter pf(ParticleFilterConfig{}, 3);
  const Eigen::Matrix2f R = ObservationNoise(0.06f, 3.0f);
  pf.Init({0, 0}, R);
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, std::sqrt(R(0, 0)));
  for (int k = 1; k <= 60; ++k) {
    pf.Predict(1.0 / 30);
    const float t = k / 30.0f;
    pf.Update({1.0f * t + noise(rng), -0.5f * t + noise(rng)}, R);
  }
  const Eigen::Vector4f x = pf.Mean();
  EXPECT_NEAR(x[0], 2.0f, 0.06f);
  EXPECT_NEAR(x[1], -1.0f, 0.06f);
  EXPECT_NEAR(x[2], 1.0f, 0.25f);
  EXPECT_NEAR(x[3], -0.5f, 0.25f);
  EXPECT_GT(pf.resamples(), 0) << "ESS < N/2 must trigger systematic resampling";
  EXPECT_GT(pf.EffectiveSampleSize(), 1.0);
}

TEST(ParticleFilter, SameSeedSameEstimate) {
  auto run = [](std::uint32_t seed) {
    ParticleFilter pf(ParticleFilterConfig{}, seed);
    const Eigen::Matrix2f R = ObservationNoise(0.06f, 3.0f);
    pf.Init({1, 1}, R);
    for (int k = 0; k < 10; ++k) {
      pf.Predict(0.1);
      pf.Update({1.0f + 0.1f * k, 1.0f}, R);
    }
    return pf.Mean();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(MotionModel, NoiseMatricesFollowEqs6And7) {
  const Eigen::Matrix4f Q = ProcessNoise(0.1, 2.0f, 3.0f);
  // G diag(4, 9) Gᵀ with G = [dt²/2 0; 0 dt²/2; dt 0; 0 dt].
  EXPECT_NEAR(Q(0, 0), 0.005f * 0.005f * 4, 1e-9f);
  EXPECT_NEAR(Q(0, 2), 0.005f * 0.1f * 4, 1e-8f);
  EXPECT_NEAR(Q(3, 3), 0.01f * 9, 1e-7f);
  EXPECT_NEAR(Q(0, 1), 0.0f, 1e-12f);
  const Eigen::Matrix2f R = ObservationNoise(0.06f, 2.0f, 0.0f);  // Eq. (7) alone
  EXPECT_NEAR(R(0, 0), 0.06f * 0.06f / 12 + std::pow(1.4e-3f * 4, 2), 1e-9f);
  EXPECT_NEAR(ObservationNoise(0.06f, 2.0f, 0.08f)(1, 1), R(1, 1) + 0.0064f, 1e-7f);
  EXPECT_EQ(R(0, 1), 0.0f);
  Eigen::Matrix2f S;
  S << 4, 0, 0, 1;
  EXPECT_NEAR(MahalanobisSquared({2, 1}, {0, 0}, S), 1.0f + 1.0f, 1e-6f);  // Eq. (12)
}

double BruteForce(const std::vector<std::vector<double>>& c, double forbidden) {
  const int rows = int(c.size()), cols = int(c[0].size());
  std::vector<int> perm(std::max(rows, cols));
  std::iota(perm.begin(), perm.end(), 0);
  double best = 1e300;
  do {
    double s = 0;
    for (int i = 0; i < rows; ++i)
      s += perm[i] < cols ? std::min(c[i][perm[i]], forbidden) : forbidden;
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomRectangularProblems) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 5, cols = 1 + (trial / 5) % 5;
    std::vector<std::vector<double>> c(rows, std::vector<double>(cols));
    for (auto& r : c)
      for (auto& x : r) x = u(rng) < 1.5 ? 1e9 : u(rng);  // some pairs forbidden
    const std::vector<int> a = SolveAssignment(c, 1e9);
    double s = 0;
    std::vector<char> used(cols, 0);
    for (int i = 0; i < rows; ++i) {
      if (a[i] < 0) {
        s += 1e9;
        continue;
      }
      ASSERT_FALSE(used[a[i]]) << "a column assigned twice";
      used[a[i]] = 1;
      ASSERT_LT(c[i][a[i]], 1e9) << "a forbidden pair assigned";
      s += c[i][a[i]];
    }
    ASSERT_NEAR(s, BruteForce(c, 1e9), 1e-6) << "trial " << trial;
  }
  EXPECT_TRUE(SolveAssignment({}, 1e9).empty());
}

TEST(ColorHistogram, BinsAgreeWithOpenCvHsv) {
  std::mt19937 rng(4);
  int compared = 0;
  for (int k = 0; k < 5000; ++k) {
    const std::uint8_t r = rng(), g = rng(), b = rng();
    cv::Mat px(1, 1, CV_8UC3, cv::Scalar(r, g, b)), hsv;
    cv::Mat px32;
    px.convertTo(px32, CV_32F, 1.0 / 255);
    cv::cvtColor(px32, hsv, cv::COLOR_RGB2HSV);  // H [0, 360), S, V in [0, 1]
    const cv::Vec3f h = hsv.at<cv::Vec3f>(0, 0);
    const int bin = ColorHistogram::BinOf(r, g, b);
    if (h[1] < 0.2f || h[2] < 0.15f) {
      EXPECT_GE(bin, ColorHistogram::kHueBins * ColorHistogram::kSatBins);
      continue;
    }
    // Skip colours within a hair of a bin edge, where float rounding may pick either side.
    const float hue_pos = h[0] / 360.0f * ColorHistogram::kHueBins;
    const float sat_pos = (h[1] - 0.2f) / 0.8f * ColorHistogram::kSatBins;
    if (std::fabs(hue_pos - std::round(hue_pos)) < 1e-3f ||
        std::fabs(sat_pos - std::round(sat_pos)) < 1e-3f)
      continue;
    EXPECT_EQ(bin / ColorHistogram::kSatBins, std::min(7, int(hue_pos)))
        << int(r) << " " << int(g) << " " << int(b);
    EXPECT_EQ(bin % ColorHistogram::kSatBins, std::min(3, int(sat_pos)));
    ++compared;
  }
  EXPECT_GT(compared, 2500);
}

TEST(ColorHistogram, BinsOfARowAreBinOfEveryColour) {
  // Every one of the 2^24 colours, a row of 256 blues at a time, against the branching BinOf.
  std::vector<std::uint8_t> row(3 * 256);
  std::vector<std::int32_t> bins(256);
  int wrong = 0;
  for (int r = 0; r < 256; ++r)
    for (int g = 0; g < 256; ++g) {
      for (int b = 0; b < 256; ++b) {
        row[3 * b] = std::uint8_t(r), row[3 * b + 1] = std::uint8_t(g),
                row[3 * b + 2] = std::uint8_t(b);
      }
      ColorHistogram::BinsOf(row.data(), 256, bins.data());
      for (int b = 0; b < 256; ++b)
        if (bins[b] != ColorHistogram::BinOf(std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)) &&
            ++wrong <= 5)
          ADD_FAILURE() << r << " " << g << " " << b << ": " << bins[b];
    }
  EXPECT_EQ(wrong, 0);
}

RgbImage Stripes(std::uint8_t r1, std::uint8_t g1, std::uint8_t b1, std::uint8_t r2,
                 std::uint8_t g2, std::uint8_t b2) {
  RgbImage img{100, 200, std::vector<std::uint8_t>(100 * 200 * 3)};
  for (int v = 0; v < 200; ++v)
    for (int u = 0; u < 100; ++u) {
      std::uint8_t* p = &img.rgb[3 * (v * 100 + u)];
      const bool inner = std::abs(u - 50) < 20 && std::abs(v - 100) < 40;
      p[0] = inner ? r1 : r2, p[1] = inner ? g1 : g2, p[2] = inner ? b1 : b2;
    }
  return img;
}

TEST(ColorHistogram, BhattacharyyaMatchesOpenCvAndTheKernelFavoursTheCentre) {
  const RgbImage img = Stripes(220, 30, 30, 30, 30, 220);  // red centre, blue surround
  const ColorHistogram h = ComputeColorHistogram(img, {0, 0, 100, 200});
  const int red = ColorHistogram::BinOf(220, 30, 30), blue = ColorHistogram::BinOf(30, 30, 220);
  // The red square (|x|, |y| < 0.4 of the half-axes) is 0.64/π = 20 % of the ellipse's area; the
  // Epanechnikov weight gives it (0.64 − 0.0683) / (π/2) = 36 %.
  EXPECT_NEAR(h.bins[red], 0.364f, 0.02f);
  EXPECT_NEAR(h.bins[red] + h.bins[blue], 1.0f, 1e-5f);
  const ColorHistogram other =
      ComputeColorHistogram(Stripes(30, 30, 220, 220, 30, 30), {0, 0, 100, 200});
  cv::Mat a(1, ColorHistogram::kBins, CV_32F, const_cast<float*>(h.bins.data()));
  cv::Mat b(1, ColorHistogram::kBins, CV_32F, const_cast<float*>(other.bins.data()));
  EXPECT_NEAR(BhattacharyyaDistance(h, other), cv::compareHist(a, b, cv::HISTCMP_BHATTACHARYYA),
              1e-4);
  EXPECT_NEAR(BhattacharyyaDistance(h, h), 0.0f, 1e-3f);
  EXPECT_NEAR(BhattacharyyaCoefficient(h, h), 1.0f, 1e-5f);
}

TEST(ColorHistogram, DepthMaskKeepsTheBackgroundOut) {
  const RgbImage img = Stripes(220, 30, 30, 30, 30, 220);
  std::vector<float> depth(100 * 200, 6.0f);  // the blue surround is a wall 6 m away
  for (int v = 61; v < 140; ++v)
    for (int u = 31; u < 70; ++u) depth[v * 100 + u] = 3.0f;  // the red person at 3 m
  const ColorHistogram h = ComputeColorHistogram(img, {0, 0, 100, 200}, depth.data(), 3.0f);
  EXPECT_NEAR(h.bins[ColorHistogram::BinOf(220, 30, 30)], 1.0f, 1e-5f);
}

TEST(Search, FollowsThePapersWorkedExample) {
  EXPECT_EQ(SearchOrder(1, 45.0f), (std::vector<int>{1, 0, 2, 7, 3, 6, 4, 5}));
  EXPECT_EQ(SearchOrder(1, -45.0f), (std::vector<int>{1, 0, 2, 7, 3, 6, 4, 5}));
  EXPECT_EQ(SearchOrder(1, 0.0f), (std::vector<int>{0, 7, 1, 6, 2, 5, 3, 4}));
  std::vector<int> two = SearchOrder(2, 100.0f);
  EXPECT_EQ(two.size(), 16u);
  EXPECT_EQ(two[0], 4);  // floor(100 / 22.5)
  std::sort(two.begin(), two.end());
  EXPECT_EQ(std::unique(two.begin(), two.end()) - two.begin(), 16);

  const auto p = SearchPoints({1, 2}, 45.0f, 0.5f, 1.7f);
  ASSERT_EQ(p.size(), 8u);
  EXPECT_NEAR((p[0] - Eigen::Vector2f(1, 2)).norm(), 2.0f * 1.1f, 1e-5f);       // (N+1)·(w+h)/2
  EXPECT_NEAR(std::atan2(p[0].y() - 2, p[0].x() - 1), float(M_PI) / 4, 1e-5f);  // direction 1
  const auto m = SearchPoints({1, 2}, -45.0f, 0.5f, 1.7f);
  EXPECT_NEAR(m[0].y() - 2, -(p[0].y() - 2), 1e-5f);  // mirrored for φ < 0
}

// A small world for the tracker: people as (position, colour) per frame.
struct Walker {
  Eigen::Vector2f start, velocity;
  ColorHistogram color;
  bool visible_from = true;
};

ColorHistogram Solid(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  ColorHistogram h;
  h.bins[ColorHistogram::BinOf(r, g, b)] = 1.0f;
  h.mass = 1.0f;
  return h;
}

const Tracker::Probe kNever = [](const Eigen::Vector2f&) { return false; };
const Tracker::Probe kAlways = [](const Eigen::Vector2f&) { return true; };

/// A detection at `at` in `colour` with HOG's ρ (NaN: none).
TrackDetection Seen(Eigen::Vector2f at, ColorHistogram colour, double rho_hog = 0.7) {
  TrackDetection d;
  d.position = at;
  d.color = colour;
  d.rho_hog = rho_hog;
  return d;
}

std::map<int, int> TrackIdsOf(const TrackerFrame& f) {  // detection index → track id
  std::map<int, int> m;
  for (const auto& r : f.tracks)
    if (r.detection >= 0) m[r.detection] = r.id;
  return m;
}

TEST(Tracker, CrossingPeopleKeepTheirIdentities) {
  Tracker tracker(TrackerConfig{});
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0.0f, 0.03f);
  std::map<int, int> first;
  for (int k = 0; k < 120; ++k) {
    const float t = k / 30.0f;
    // Two people cross paths at t = 2 s, one in red, one in blue.
    std::vector<TrackDetection> d(2);
    d[0].position = {3.0f + n(rng), -1.0f + 1.0f * t + n(rng)};
    d[0].color = Solid(220, 30, 30);
    d[1].position = {3.3f + n(rng), 1.0f - 1.0f * t + n(rng)};
    d[1].color = Solid(30, 30, 220);
    for (auto& x : d) x.rho_hog = 0.7;
    const TrackerFrame f = tracker.Update(t, d, kNever, kAlways);
    const auto ids = TrackIdsOf(f);
    if (k == 10) first = ids;
    if (k > 10) {
      EXPECT_EQ(ids, first) << "frame " << k;
    }
  }
}

TEST(Tracker, LookAlikesAreKeptApartByMotion) {
  Tracker tracker(TrackerConfig{});
  std::map<int, int> first;
  for (int k = 0; k < 90; ++k) {
    const float t = k / 30.0f;
    std::vector<TrackDetection> d(2);  // same clothes, 0.6 m apart, walking side by side
    d[0].position = {2.0f + 0.8f * t, 0.0f};
    d[1].position = {2.0f + 0.8f * t, 0.6f};
    for (auto& x : d) x.color = Solid(220, 30, 30), x.rho_hog = 0.7;
    // The order of detections changes from frame to frame: identity must come from motion.
    if (k % 2) std::swap(d[0], d[1]);
    const TrackerFrame f = tracker.Update(t, d, kNever, kAlways);
    std::map<int, int> by_side;  // side (0 / 1) → id
    for (const auto& r : f.tracks)
      if (r.detection >= 0) by_side[d[r.detection].position.y() > 0.3f] = r.id;
    if (k == 10) first = by_side;
    if (k > 10) {
      EXPECT_EQ(by_side, first) << "frame " << k;
    }
  }
}

TEST(Tracker, TargetLostThenSearchedForThenRecoveredByColour) {
  TrackerConfig cfg;
  Tracker tracker(cfg);
  int target = -1;
  bool searched = false, alerted = false;
  for (int k = 0; k < 600; ++k) {
    const float t = k / 30.0f;
    std::vector<TrackDetection> d;
    const bool present = t < 3.0f || t > 12.0f;  // gone for 9 s
    TrackDetection other;                        // someone else in green stays in view all along
    other.position = {4.0f, -1.5f};
    other.color = Solid(30, 200, 30);
    other.rho_hog = 0.7;
    if (present) {
      TrackDetection me;
      me.position = t < 3.0f ? Eigen::Vector2f(2.0f + 0.5f * t, 0.0f) : Eigen::Vector2f(1.0f, 2.0f);
      me.color = Solid(220, 30, 30);
      me.rho_hog = 0.7;
      d.push_back(me);
    }
    d.push_back(other);
    const TrackerFrame f =
        tracker.Update(t, d, kNever, [&](const Eigen::Vector2f&) { return false; });
    if (k == 20) target = f.target_id;
    if (t > 4.0f && t < 12.0f) {
      EXPECT_TRUE(f.target_lost) << t;
      searched |= f.search_points.size() == 8;
      alerted |= f.alert;
    }
    if (t > 12.5f) {
      EXPECT_FALSE(f.target_lost) << t;
      EXPECT_EQ(f.target_id, target);
      const auto it = std::find_if(f.tracks.begin(), f.tracks.end(),
                                   [&](const TrackReport& r) { return r.id == target; });
      ASSERT_NE(it, f.tracks.end());
      EXPECT_NEAR(it->x[0], 1.0f, 0.1f);  // re-acquired where it came back, far from where it left
    }
  }
  EXPECT_GT(target, 0);
  EXPECT_TRUE(searched);
  EXPECT_TRUE(alerted) << "after 8 s lost the first search layer has failed";
}

/// A red person walking at 0.6 m/s along x, 30 frames a second, hidden behind something in frames
/// [hide_from, hide_to): the tracker's report of them in every frame.
std::vector<TrackReport> WalkBehindSomething(const TrackerConfig& c, int frames, int hide_from,
                                             int hide_to) {
  Tracker tracker(c);
  std::vector<TrackReport> out;
  for (int k = 0; k < frames; ++k) {
    const float t = k / 30.0f;
    std::vector<TrackDetection> d;
    const bool hidden = k >= hide_from && k < hide_to;
    if (!hidden) {
      TrackDetection me;
      me.position = {2.0f + 0.6f * t, 0.0f};
      me.color = Solid(220, 30, 30);
      me.rho_hog = 0.7;
      d.push_back(me);
    }
    const TrackerFrame f = tracker.Update(t, d, hidden ? kAlways : kNever, kAlways);
    EXPECT_EQ(f.tracks.size(), 1u) << "frame " << k << ": one person, one track";
    if (f.tracks.size() != 1u) return {};
    out.push_back(f.tracks[0]);
  }
  return out;
}

TEST(Tracker, OccludedTracksCoastWithoutColour) {
  const std::vector<TrackReport> r = WalkBehindSomething(TrackerConfig{}, 90, 40, 55);
  ASSERT_EQ(r.size(), 90u);
  for (int k = 40; k < 55; ++k) EXPECT_EQ(r[k].state, TrackState::kOccluded) << "frame " << k;
  for (int k = 61; k < 90; ++k) EXPECT_EQ(r[k].state, TrackState::kConfirmed) << "frame " << k;
}

TEST(Tracker, AHiddenPersonIsReportedOnlyWhileThePredictionIsFresh) {
  // A person walks behind something for 2 s. The track stays occluded all that time, ready to take
  // them back, but is reported as a person (tracks_mot.csv) only for report_hidden_s.
  TrackerConfig c;
  const std::vector<TrackReport> r = WalkBehindSomething(c, 150, 40, 100);
  ASSERT_EQ(r.size(), 150u);
  int occluded = 0, reported = 0;
  for (int k = 40; k < 100; ++k) {
    occluded += r[k].state == TrackState::kOccluded;
    reported += r[k].reported;
    EXPECT_NEAR(r[k].unseen_s, (k - 39) / 30.0, 1e-6) << "frame " << k;
  }
  EXPECT_EQ(occluded, 60) << "kept as occluded all the time it is hidden";
  EXPECT_EQ(reported, 15) << "reported while unseen for at most 0.5 s (frames 40-54)";
  for (int k = 100; k < 150; ++k) {
    EXPECT_TRUE(r[k].reported) << "frame " << k;
    EXPECT_EQ(r[k].unseen_s, 0.0) << "frame " << k;
    EXPECT_EQ(r[k].id, r[0].id) << "taken back with its id, frame " << k;
  }
  c.report_hidden_s = 3.0;
  reported = 0;
  for (const TrackReport& h : WalkBehindSomething(c, 150, 40, 100)) reported += h.reported;
  EXPECT_EQ(reported, 150 - 2) << "--report-hidden 3: every frame but the two tentative ones";
}

TEST(Tracker, ADuplicateStartedOnASharpTurnIsMergedIntoTheTarget) {
  // A person walking 0.7 m/s along x turns 90° at t = 2 s into a 1.5 m/s sprint along y: the
  // target's constant-velocity prediction misses the turn and a second track starts on them.
  // The target, coasting, takes that track over when it is confirmed (re-identification of a
  // coasting track); until 2026-12 both were live for a while, and the merge below did it.
  const auto run = [](std::size_t* most_live, bool* second) {
    Tracker tracker(TrackerConfig{});
    std::mt19937 rng(4);
    std::normal_distribution<float> n(0.0f, 0.03f);
    int target = -1;
    *most_live = 0, *second = false;
    for (int k = 0; k < 150; ++k) {
      const float t = k / 30.0f;
      TrackDetection me;
      me.position = t < 2.0f ? Eigen::Vector2f(3.0f + 0.7f * t, 0.0f)
                             : Eigen::Vector2f(4.4f, 1.5f * (t - 2.0f));
      const Eigen::Vector2f truth = me.position;
      me.position += Eigen::Vector2f(n(rng), n(rng));
      me.color = Solid(220, 30, 30);
      me.rho_hog = 0.7;
      const TrackerFrame f = tracker.Update(t, {me}, kNever, kAlways);
      if (k == 20) target = f.target_id;
      std::vector<int> live;
      for (const auto& r : f.tracks) {
        if (r.state == TrackState::kConfirmed || r.state == TrackState::kOccluded)
          live.push_back(r.id);
        *second |= k > 20 && r.id != target;
      }
      *most_live = std::max(*most_live, live.size());
      if (k >= 90) {  // 1 s after the turn: one track, the target's, on the person
        ASSERT_EQ(live, std::vector<int>{target}) << "frame " << k;
        EXPECT_LT((f.tracks[0].x.head<2>() - truth).norm(), 0.3f) << "frame " << k;
      }
    }
    ASSERT_GT(target, 0);
  };
  std::size_t most_live = 0;
  bool second = false;
  run(&most_live, &second);
  EXPECT_TRUE(second) << "the turn did start a second track (the case under test)";
  EXPECT_EQ(most_live, 1u) << "taken over as it was confirmed";
}

TEST(Tracker, TwoTracksBornOnOnePersonSplitInTwoAreMerged) {
  // For the first 0.5 s one person is seen as two detections 0.3 m apart (a cluster split at the
  // arm); then as one, between them. Both halves' tracks are confirmed in frame 2: two live tracks
  // of one colour within merge_distance are one person, and the older (the target) keeps it. Born
  // together, neither is the other come back, so re-identification leaves them alone.
  const auto run = [](float merge_distance_m, int* most_confirmed, int* live_at_end) {
    TrackerConfig c;
    c.merge_distance_m = merge_distance_m;
    Tracker tracker(c);
    TrackerFrame f;
    *most_confirmed = 0;
    for (int k = 0; k < 30; ++k) {
      const float t = k / 30.0f;
      const Eigen::Vector2f at(3.0f + 0.5f * t, 0.0f);
      std::vector<TrackDetection> d;
      if (t < 0.5f) {
        d = {Seen(at + Eigen::Vector2f(0, 0.15f), Solid(220, 30, 30)),
             Seen(at - Eigen::Vector2f(0, 0.15f), Solid(220, 30, 30))};
      } else {
        d = {Seen(at, Solid(220, 30, 30))};
      }
      f = tracker.Update(t, d, kNever, kAlways);
      int confirmed = 0;
      for (const auto& r : f.tracks) confirmed += r.state == TrackState::kConfirmed;
      *most_confirmed = std::max(*most_confirmed, confirmed);
    }
    *live_at_end = 0;
    for (const auto& r : f.tracks)
      *live_at_end += r.state == TrackState::kConfirmed || r.state == TrackState::kOccluded;
    EXPECT_EQ(f.target_id, 1);
  };
  int most = 0, live = 0;
  run(TrackerConfig{}.merge_distance_m, &most, &live);
  EXPECT_EQ(most, 1) << "merged as they were confirmed";
  EXPECT_EQ(live, 1);
  run(0.0f, &most, &live);
  EXPECT_EQ(most, 2) << "without the merge: two people (the case under test)";
  EXPECT_EQ(live, 2) << "... and the second coasts on";
}

TEST(Tracker, ALostTargetTakesOverTheTrackItsReturnStarted) {
  Tracker tracker(TrackerConfig{});
  int target = -1;
  TrackerFrame f;
  for (int k = 0; k < 300; ++k) {
    const float t = k / 30.0f;
    std::vector<TrackDetection> d;
    if (t < 2.0f || t > 6.0f) {  // gone for 4 s, back 1.5 m away
      TrackDetection me;
      me.position = t < 2.0f ? Eigen::Vector2f(3.0f, 0.0f) : Eigen::Vector2f(3.0f, 1.5f);
      me.color = Solid(220, 30, 30);
      me.rho_hog = t < 7.0f ? 0.1 : 0.7;  // the first second back: below the recovery gate
      d.push_back(me);
    }
    f = tracker.Update(t, d, kNever, kAlways);
    if (k == 20) target = f.target_id;
  }
  ASSERT_GT(target, 0);
  EXPECT_EQ(f.target_id, target);
  EXPECT_FALSE(f.target_lost);
  ASSERT_EQ(f.tracks.size(), 1u) << "the track the return started is merged away";
  EXPECT_EQ(f.tracks[0].id, target);
  EXPECT_NEAR(f.tracks[0].x[1], 1.5f, 0.1f);
}

TEST(Tracker, AnOccludedTrackDoesNotTakeSomeoneInFullViewOfAnotherColour) {
  // The red target is hidden behind something for 1 s; half-way a green person in full view
  // appears 0.4 m from where the target would be. The occluded track must wait for red.
  Tracker tracker(TrackerConfig{});
  int target = -1;
  for (int k = 0; k < 120; ++k) {
    const float t = k / 30.0f;
    const Eigen::Vector2f red(2.0f + 0.5f * t, 0.0f);
    const bool hidden = k >= 40 && k < 70;
    std::vector<TrackDetection> d;
    if (!hidden) {
      TrackDetection me;
      me.position = red;
      me.color = Solid(220, 30, 30);
      me.rho_hog = 0.7;
      d.push_back(me);
    } else if (k >= 55) {  // after half a second of coasting its gate has grown
      TrackDetection other;
      other.position = red + Eigen::Vector2f(0.3f, 0.25f);
      other.color = Solid(30, 200, 30);
      other.rho_hog = 0.7;
      d.push_back(other);
    }
    // Only the target's spot is hidden (the green person is in full view).
    const Tracker::Probe behind = [&](const Eigen::Vector2f& p) {
      return hidden && (p - red).norm() < 0.2f;
    };
    const TrackerFrame f = tracker.Update(t, d, behind, kAlways);
    if (k == 20) target = f.target_id;
    for (const auto& r : f.tracks)
      if (r.id == target && hidden) {
        EXPECT_EQ(r.detection, -1) << "frame " << k;
      }
    if (k > 75) {
      const auto it = std::find_if(f.tracks.begin(), f.tracks.end(),
                                   [&](const TrackReport& r) { return r.id == target; });
      ASSERT_NE(it, f.tracks.end()) << k;
      EXPECT_LT((it->x.head<2>() - red).norm(), 0.15f) << "frame " << k;
    }
  }
}

TEST(Tracker, PartialViewsKeepATrackButNeverRecoverOneNorMakeAStrangerStandingOneAPerson) {
  // The target walks towards the robot's camera until only its torso is seen (partial views),
  // then leaves for 2 s and comes back partial; a stranger standing, seen only partially, is
  // never a person (a tentative track at most: a partial view is confirmed only by walking).
  Tracker tracker(TrackerConfig{});
  auto det = [](Eigen::Vector2f at, ColorHistogram c, bool partial) {
    TrackDetection d = Seen(at, c, partial ? std::numeric_limits<double>::quiet_NaN() : 0.7);
    d.partial = partial;
    return d;
  };
  int target = -1;
  for (int k = 0; k < 240; ++k) {
    const float t = k / 30.0f;
    std::vector<TrackDetection> d;
    const Eigen::Vector2f me(2.5f + 0.3f * std::min(t, 3.0f), 0.0f);
    if (t < 5.0f || t > 7.0f) d.push_back(det(me, Solid(220, 30, 30), t >= 1.0f));
    d.push_back(det({2.0f, 1.5f}, Solid(30, 30, 220), true));  // a stranger, partial only
    // Someone in green, partially seen, where the target is: not the target's colour.
    if (t > 3.5f && t < 4.0f)
      d.push_back(det(me + Eigen::Vector2f(0.1f, 0), Solid(30, 200, 30), true));
    const TrackerFrame f = tracker.Update(t, d, kNever, kAlways);
    if (target < 0) target = f.target_id;
    for (const auto& r : f.tracks) {
      if (r.id != 1) {
        EXPECT_EQ(r.state, TrackState::kTentative) << "frame " << k << ": track " << r.id;
        continue;
      }
      if (r.detection >= 0) {
        EXPECT_NE(d[r.detection].color.bins, Solid(30, 200, 30).bins) << k;
      }
    }
    if (t > 1.0f && t < 5.0f) {
      ASSERT_FALSE(f.tracks.empty()) << k;
      EXPECT_EQ(f.tracks[0].id, 1) << k;
      EXPECT_EQ(f.tracks[0].state, TrackState::kConfirmed) << "frame " << k;
      EXPECT_LT((f.tracks[0].x.head<2>() - me).norm(), 0.1f) << "frame " << k;
    }
    if (t > 6.0f) {
      EXPECT_TRUE(f.target_lost) << "frame " << k << ": only a full view recovers";
    }
  }
  EXPECT_EQ(target, 1);
}

TEST(Tracker, SomeoneSeenOnlyPartiallyWhoWalksBecomesATrack) {
  // One who cuts in 1 m before the robot, too near to be seen whole: partial views only, walking
  // across at 1 m/s for 1 s. Confirmed once seen in weak_birth_hits frames in a row and 0.25 m
  // from where it started; with partial_births off, never a track.
  const auto run = [](bool partial_births) {
    TrackerConfig c;
    c.partial_births = partial_births;
    Tracker tracker(c);
    int confirmed_at = -1, started = 0;
    for (int k = 0; k < 30; ++k) {
      const float t = k / 30.0f;
      TrackDetection d = Seen({1.0f, -0.5f + 1.0f * t}, Solid(200, 40, 40),
                              std::numeric_limits<double>::quiet_NaN());
      d.partial = true;
      const TrackerFrame f = tracker.Update(t, {d}, kNever, kAlways);
      started = std::max(started, int(f.tracks.size()));
      for (const auto& r : f.tracks)
        if (r.state == TrackState::kConfirmed && confirmed_at < 0) confirmed_at = k;
    }
    return std::make_pair(confirmed_at, started);
  };
  EXPECT_EQ(run(true), std::make_pair(9, 1)) << "10 frames, 0.3 m walked";
  EXPECT_EQ(run(false), std::make_pair(-1, 0));
}

TEST(Tracker, LowConfidenceDetectionsAreMatchedSecondToTracksLeftWithoutOne) {
  // ByteTrack's two stages. A (red) and B (blue) walk side by side, confirmed. Then for 2 s HOG
  // rejects A (low confidence only), B's confident detection is 0.15 m off its path and a
  // low-confidence blue candidate lies on the path, nearer to B's prediction; a grey chair is a
  // low-confidence candidate throughout.
  Tracker tracker(TrackerConfig{});
  auto det = [](Eigen::Vector2f at, ColorHistogram c, bool low) {
    TrackDetection d = Seen(at, c, low ? 0.0 : 0.7);
    d.low_confidence = low;
    return d;
  };
  int a = -1, b = -1;
  for (int k = 0; k < 120; ++k) {
    const float t = k / 30.0f;
    const bool rejected = t >= 1.0f && t < 3.0f;
    const Eigen::Vector2f pa(3.0f + 0.5f * t, 0.0f), pb(3.0f + 0.5f * t, 1.0f);
    const Eigen::Vector2f off(0.0f, rejected ? 0.15f : 0.0f);
    std::vector<TrackDetection> d = {det(pa, Solid(220, 30, 30), rejected),
                                     det(pb + off, Solid(30, 30, 220), false),
                                     det({6.0f, -1.5f}, Solid(128, 128, 128), true)};
    if (rejected) d.push_back(det(pb, Solid(30, 30, 220), true));
    const TrackerFrame f = tracker.Update(t, d, kNever, kAlways);
    const auto ids = TrackIdsOf(f);
    if (k == 10) a = ids.at(0), b = ids.at(1);
    if (k <= 10) continue;
    EXPECT_EQ(ids.count(0) ? ids.at(0) : -1, a) << "frame " << k << ": A kept by its weak views";
    EXPECT_EQ(ids.count(1) ? ids.at(1) : -1, b) << "frame " << k << ": B takes its confident one";
    for (const auto& r : f.tracks) {
      if (r.id == a || r.id == b) {
        EXPECT_EQ(r.state, TrackState::kConfirmed) << "frame " << k;
      } else {  // the chair: a candidate that never walks, so never a person
        EXPECT_EQ(r.detection, 2) << "frame " << k << ": track " << r.id;
        EXPECT_EQ(r.state, TrackState::kTentative) << "frame " << k << ": the chair";
      }
    }
  }
}

TEST(Tracker, ATentativeTrackNeedsItsHitsWithinTheWindowNotInARow) {
  // confirm_hits 3 within confirm_window 5: seen in frames 0, 1, 3 it is confirmed at frame 3
  // (one frame missed); seen in frames 0, 2, 5 it cannot have 3 by frame 4 and is dropped, and
  // the view at frame 5 starts a new tentative track.
  const auto run = [](std::vector<int> seen_in) {
    Tracker tracker(TrackerConfig{});
    std::vector<TrackerFrame> out;
    for (int k = 0; k < 6; ++k) {
      std::vector<TrackDetection> d;
      if (std::count(seen_in.begin(), seen_in.end(), k))
        d.push_back(Seen({3.0f + 0.03f * k, 0.0f}, Solid(220, 30, 30)));
      out.push_back(tracker.Update(k / 30.0, d, kNever, kAlways));
    }
    return out;
  };
  const auto a = run({0, 1, 3});
  ASSERT_EQ(a[2].tracks.size(), 1u);
  EXPECT_EQ(a[2].tracks[0].state, TrackState::kTentative) << "frame 2, missed, still tentative";
  ASSERT_EQ(a[3].tracks.size(), 1u);
  EXPECT_EQ(a[3].tracks[0].state, TrackState::kConfirmed);
  EXPECT_EQ(a[3].tracks[0].id, a[0].tracks[0].id);
  const auto b = run({0, 2, 5});
  ASSERT_EQ(b[2].tracks.size(), 1u);
  EXPECT_EQ(b[2].tracks[0].state, TrackState::kTentative);
  EXPECT_TRUE(b[4].tracks.empty()) << "2 hits, and 1 frame left of 5";
  ASSERT_EQ(b[5].tracks.size(), 1u);
  EXPECT_EQ(b[5].tracks[0].state, TrackState::kTentative);
  EXPECT_NE(b[5].tracks[0].id, b[0].tracks[0].id);
}

TEST(Tracker, ARejectedPersonWhoWalksBecomesATrackAndStaticClutterNever) {
  // Two candidates HOG rejects in every frame for 3 s: a person walking at 1 m/s and a coat
  // stand whose cluster jitters by 5 cm. The walker is confirmed once it has been seen in
  // weak_birth_hits frames in a row and walked 0.25 m; the stand never. Without low-confidence
  // births (weak_birth_hits 0, ByteTrack's rule) the walker is never a track.
  const auto run = [](int weak_birth_hits, int* walker_confirmed_at, int* stand_confirmed) {
    TrackerConfig c;
    c.weak_birth_hits = weak_birth_hits;
    Tracker tracker(c);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
    *walker_confirmed_at = -1, *stand_confirmed = 0;
    for (int k = 0; k < 90; ++k) {
      const float t = k / 30.0f;
      std::vector<TrackDetection> d = {
          Seen({3.0f, -1.0f + 1.0f * t}, Solid(30, 160, 60), 0.0),
          Seen({4.0f + jitter(rng), 1.5f + jitter(rng)}, Solid(120, 110, 100), 0.0)};
      for (auto& x : d) x.low_confidence = true;
      const TrackerFrame f = tracker.Update(t, d, kNever, kAlways);
      for (const auto& r : f.tracks) {
        if (r.state != TrackState::kConfirmed) continue;
        if (r.detection == 0 && *walker_confirmed_at < 0) *walker_confirmed_at = k;
        if (r.detection == 1) ++*stand_confirmed;
      }
    }
  };
  int walker = -1, stand = 0;
  run(TrackerConfig{}.weak_birth_hits, &walker, &stand);
  EXPECT_EQ(walker, 9) << "10 frames seen, 0.3 m walked";
  EXPECT_EQ(stand, 0);
  run(0, &walker, &stand);
  EXPECT_EQ(walker, -1);
  EXPECT_EQ(stand, 0);
}

TEST(Tracker, ClutterThatOdometryDriftsIsNeverAPerson) {
  // A coat stand HOG rejects for 30 s, seen from a robot whose odometry drifts by 2 cm/s: in the
  // world the stand creeps 0.6 m. The walk of weak_birth_travel_m is counted within
  // weak_birth_window_s, so the stand never walks it; counted from its birth it would, at 12.5 s.
  const auto confirmed_at = [](double window_s) {
    TrackerConfig c;
    c.weak_birth_window_s = window_s;
    Tracker tracker(c);
    for (int k = 0; k < 900; ++k) {
      const float t = k / 30.0f;
      TrackDetection d = Seen({4.0f + 0.02f * t, 1.5f}, Solid(120, 110, 100), 0.0);
      d.low_confidence = true;
      for (const auto& r : tracker.Update(t, {d}, kNever, kAlways).tracks)
        if (r.state == TrackState::kConfirmed) return k;
    }
    return -1;
  };
  EXPECT_EQ(confirmed_at(TrackerConfig{}.weak_birth_window_s), -1);
  EXPECT_NEAR(confirmed_at(1e9), 12.5 * 30, 2);
}

TEST(Tracker, ARejectedPersonWhoWaitsWithAPersonsProfileBecomesATrack) {
  // Three candidates HOG rejects in every frame for 3 s, each jittering by 5 cm where it stands:
  // a person with a standing person's profile in depth, a coat stand without one, and a person
  // whose profile is lost in frame 5 (an arm raised). The first is confirmed after
  // weak_birth_hits frames with the profile, the third 10 frames after its lapse, the stand
  // never; with weak_birth_profile off none is.
  const auto run = [](bool by_profile, std::array<int, 3>* confirmed_at) {
    TrackerConfig c;
    c.weak_birth_profile = by_profile;
    Tracker tracker(c);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
    confirmed_at->fill(-1);
    for (int k = 0; k < 90; ++k) {
      std::vector<TrackDetection> d = {
          Seen({3.0f + jitter(rng), -1.0f + jitter(rng)}, Solid(30, 160, 60), 0.0),
          Seen({4.0f + jitter(rng), 1.5f + jitter(rng)}, Solid(120, 110, 100), 0.0),
          Seen({5.0f + jitter(rng), 0.0f + jitter(rng)}, Solid(200, 40, 40), 0.0)};
      for (auto& x : d) x.low_confidence = true;
      d[0].standing_profile = true;
      d[2].standing_profile = k != 5;
      const TrackerFrame f = tracker.Update(k / 30.0, d, kNever, kAlways);
      for (const auto& r : f.tracks)
        if (r.state == TrackState::kConfirmed && (*confirmed_at)[r.detection] < 0)
          (*confirmed_at)[r.detection] = k;
    }
  };
  std::array<int, 3> at{};
  run(true, &at);
  EXPECT_EQ(at[0], 9) << "10 frames with the profile";
  EXPECT_EQ(at[1], -1) << "the stand";
  EXPECT_EQ(at[2], 15) << "frames 6-15 with the profile again";
  run(false, &at);
  EXPECT_EQ(at, (std::array<int, 3>{-1, -1, -1}));
}

TEST(Tracker, APersonHogRejectsOnComingOutIsReidentifiedWhileTentative) {
  // A (red) walks at 1 m/s, confirmed; hidden for 0.5 s; comes out turned (0.3 m off where it was
  // last seen, out of its motion gate) and HOG rejects it from then on. A grey stand HOG rejects
  // waits 0.4 m from where A was last seen. With reid_tentative, A's new track is A again in its
  // third frame out (confirm_hits): where A can be, in A's colours; without, only once it has
  // walked weak_birth_travel_m in weak_birth_hits frames. The stand is never A. B (blue, seen
  // throughout) is the target: the target is taken back only by a confirmed track.
  const auto back_at = [](bool reid_tentative) {
    TrackerConfig c;
    c.reid_tentative = reid_tentative;
    Tracker tracker(c);
    int a = -1, back = -1;
    for (int k = 0; k < 90; ++k) {
      const float t = k / 30.0f;
      std::vector<TrackDetection> d;
      if (t < 1.0f) d.push_back(Seen({3.0f, -1.0f + 1.0f * t}, Solid(220, 30, 30)));
      if (t >= 1.5f) {
        d.push_back(Seen({3.3f + 1.0f * (t - 1.5f), -0.1f}, Solid(220, 30, 30), 0.0));
        d.push_back(Seen({3.2f, 0.3f}, Solid(128, 128, 128), 0.0));
        for (auto& x : d) x.low_confidence = true;
      }
      // B, given last so that A's detection is 0 and the stand's 1.
      TrackDetection b = Seen({6.0f, 2.0f}, Solid(30, 30, 220));
      if (k < 2)
        d.insert(d.begin(), b);
      else
        d.push_back(b);
      const TrackerFrame f = tracker.Update(t, d, kAlways, kAlways);
      auto ids = TrackIdsOf(f);
      if (k < 2) continue;
      if (k == 20) {
        a = ids.at(0);
        EXPECT_NE(f.target_id, a);
      }
      if (t < 1.5f) continue;
      for (const auto& r : f.tracks)
        if (r.id == a && r.detection == 1) ADD_FAILURE() << "frame " << k << ": the stand is A";
      if (back < 0 && ids.count(0) && ids.at(0) == a) {
        for (const auto& r : f.tracks)
          if (r.id == a) EXPECT_EQ(r.state, TrackState::kConfirmed) << "frame " << k;
        back = k - 45;  // frames out, from 0
      }
    }
    return back;
  };
  EXPECT_EQ(back_at(true), 2) << "its third frame out";
  EXPECT_EQ(back_at(false), 9) << "confirmed by its walk (10 frames, 0.3 m), then re-identified";
}

TEST(Tracker, APersonFirstSeenMixedWithAnotherIsReidentifiedByTheirViewNow) {
  // A (red) walks, confirmed, then is hidden for 0.5 s and comes out 0.6 m off the prediction, out
  // of its gate. A's first view out is half someone else's green, so the new track's model is
  // mixed; the views after it are A's red. A's id comes back with the new track's first
  // confirmed frames. C (green) comes out the same way, first seen half red: C's views are green,
  // and C keeps a new id.
  const auto comes_out = [](const ColorHistogram& own, const ColorHistogram& other, int* first_id,
                            int* back_id) {
    Tracker tracker(TrackerConfig{});
    ColorHistogram mixed = own;
    mixed.Blend(other, 0.5f);
    *first_id = *back_id = -1;
    for (int k = 0; k < 80; ++k) {
      const float t = k / 30.0f;
      std::vector<TrackDetection> d;
      if (t < 1.0f) d.push_back(Seen({3.0f + 1.0f * t, 0.0f}, Solid(220, 30, 30)));
      if (t >= 1.5f) d.push_back(Seen({4.0f + 1.0f * (t - 1.5f), 0.6f}, k == 45 ? mixed : own));
      const TrackerFrame f = tracker.Update(t, d, kAlways, kAlways);
      if (k == 20) *first_id = f.tracks.at(0).id;
      if (k == 70) {
        ASSERT_EQ(TrackIdsOf(f).count(0), 1u);
        *back_id = TrackIdsOf(f).at(0);
      }
    }
  };
  int first = 0, back = 0;
  comes_out(Solid(220, 30, 30), Solid(30, 200, 30), &first, &back);
  EXPECT_EQ(back, first) << "A is A again";
  comes_out(Solid(30, 200, 30), Solid(220, 30, 30), &first, &back);
  EXPECT_NE(back, first) << "C is not A";
  EXPECT_GT(back, 0);
}

TEST(Tracker, AnOccludedTrackUnseenTooLongIsLost) {
  // Walking, then behind something for 5 s (the probe always finds it hidden): occluded for 3 s,
  // then lost — its prediction has drifted 3 m and is no gate to trust.
  TrackerConfig c;
  Tracker tracker(c);
  for (int k = 0; k < 210; ++k) {
    const float t = k / 30.0f;
    std::vector<TrackDetection> d;
    if (t < 1.0f) {
      d.resize(1);
      d[0].position = {3.0f + 1.0f * t, 0.0f};
      d[0].color = Solid(220, 30, 30);
      d[0].rho_hog = 0.7;
    }
    const TrackerFrame f = tracker.Update(t, d, kAlways, kAlways);
    if (t < 1.0f) continue;
    ASSERT_EQ(f.tracks.size(), 1u) << k;
    const double unseen = t - (1.0 - 1.0 / 30.0);
    if (unseen < c.occluded_max_s - 0.05) {
      EXPECT_EQ(f.tracks[0].state, TrackState::kOccluded) << "frame " << k;
    }
    if (unseen > c.occluded_max_s + 0.05) {
      EXPECT_EQ(f.tracks[0].state, TrackState::kLost) << "frame " << k;
      EXPECT_TRUE(f.target_lost) << "frame " << k;
    }
  }
}

// Re-identification after an occlusion. A (red) and B (blue) walk side by side at 1 m/s and go
// behind something at t = 1 s; A turns round behind it and comes out at t = 1.8 s walking back, 1 m
// from where its coasting track predicts it, so out of that track's gate: a new track starts on A.
// Once confirmed it is A out again (in reach of where A was last seen, in A's colours) and A's
// track takes it over; B's track, as near but blue, does not. A green bystander is the target.
std::map<int, int> ReidRun(const TrackerConfig& c, int* a_id, int* b_id) {
  Tracker tracker(c);
  std::map<int, int> red_ids;  // track id on A's detection → frames
  for (int k = 0; k < 120; ++k) {
    const float t = k / 30.0f;
    const float ax = t < 1.2f ? 3.0f + t : 4.2f - (t - 1.2f);
    std::vector<TrackDetection> d = {Seen({2.0f, -2.0f}, Solid(30, 200, 30))};
    if (t < 1.0f || t >= 1.8f) d.push_back(Seen({ax, 0.0f}, Solid(220, 30, 30)));
    if (t < 1.0f) d.push_back(Seen({3.0f + t, 0.8f}, Solid(30, 30, 220)));
    const Tracker::Probe hidden = [t](const Eigen::Vector2f& p) {
      return p.y() > 0.3f || p.x() > 4.2f || (t >= 1.0f && t < 1.8f);
    };
    const TrackerFrame f = tracker.Update(t, d, hidden, kAlways);
    const auto ids = TrackIdsOf(f);
    if (k == 20) *a_id = ids.at(1), *b_id = ids.at(2);
    if (t >= 2.0f && d.size() > 1 && ids.count(1)) ++red_ids[ids.at(1)];
  }
  return red_ids;
}

TEST(Tracker, AnOccludedTrackTakesOverTheNewTrackOfItsPersonComingOutTurnedRound) {
  TrackerConfig c;
  int a = -1, b = -1;
  const std::map<int, int> red = ReidRun(c, &a, &b);
  EXPECT_NE(a, b);
  EXPECT_EQ(red, (std::map<int, int>{{a, 60}}))
      << "from t = 2 s on, A's detections go to A's track";
  c.reid_speed_mps = 0.0f;  // reach 0.35 m: A came out 0.4 m from where it was last seen
  const std::map<int, int> without = ReidRun(c, &a, &b);
  EXPECT_EQ(without.count(a), 0u) << "without re-identification a new track keeps A (the case)";
  EXPECT_EQ(without.count(b), 0u);
}

TEST(TrackerConfig, Validation) {
  TrackerConfig c;
  std::string error;
  EXPECT_TRUE(c.IsValid(&error));
  c.target_id = 0;
  EXPECT_FALSE(c.IsValid(&error));
  c = TrackerConfig{};
  c.filter.particles = 1;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("particles"), std::string::npos);
}

}  // namespace
}  // namespace pptrack
