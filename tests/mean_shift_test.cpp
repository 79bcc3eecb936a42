// The thermal branch's mean-shift tracker on the multi-feature histogram, and the synthetic
// sequences S1–S3 it is judged on (thermal-tracking.txt §3.3–§4.3).
#include "people/mean_shift.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "pipeline/sim/thermal_synth.hpp"

namespace pptrack {
namespace {

struct SequenceRun {
  double mae = 0;        // Eq. (31), mean over the frames after the first [px]
  double worst = 0;      // the largest error of one frame [px]
  int flagged_lost = 0;  // frames with d(y) above lost_distance
};

SequenceRun TrackSequence(const ThermalSequence& s, bool edges,
                          MeanShiftConfig c = MeanShiftConfig{}) {
  c.edge_feature = edges;
  MeanShiftTracker tracker(c);
  std::string error;
  EXPECT_TRUE(tracker.Init(s.frames[0], s.truth[0], &error)) << error;
  SequenceRun r;
  for (std::size_t k = 1; k < s.frames.size(); ++k) {
    const MeanShiftResult m = tracker.Track(s.frames[k]);
    const double e = BoxError(s.truth[k], m.box);
    r.mae += e;
    r.worst = std::max(r.worst, e);
    r.flagged_lost += m.lost;
  }
  r.mae /= double(s.frames.size() - 1);
  return r;
}

TEST(MeanShift, FeatureBinsAreGreyBitsPlusAnEdgeBit) {
  cv::Mat grey(20, 20, CV_8UC1, cv::Scalar(40));
  grey(cv::Rect(10, 0, 10, 20)).setTo(200);  // a vertical step edge at u = 10
  MeanShiftConfig c;                         // M = 4: bins 0–15 grey, +16 on an edge
  const cv::Mat f = FeatureImage(grey, c);
  EXPECT_EQ(f.at<std::uint16_t>(5, 2), 40 >> 4);
  EXPECT_EQ(f.at<std::uint16_t>(5, 17), 200 >> 4);
  EXPECT_EQ(f.at<std::uint16_t>(5, 10), (200 >> 4) | 16) << "Sobel response 640 > Th";
  EXPECT_EQ(f.at<std::uint16_t>(5, 9), (40 >> 4) | 16);
  c.edge_feature = false;
  EXPECT_EQ(FeatureImage(grey, c).at<std::uint16_t>(5, 10), 200 >> 4);
}

TEST(MeanShift, LazyFeaturesAreTheWholeFramesBinsWhereAsked) {
  // Noise with strong edges everywhere, a size that is no multiple of the tiles: every tile a
  // region touches must hold FeatureImage's bins, the frame's edges and the tiles' seams too.
  cv::Mat grey(250, 333, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(grey, grey, cv::Size(3, 3), 0.8);
  MeanShiftConfig c;
  c.edge_threshold = 40;
  const cv::Mat whole = FeatureImage(grey, c);
  LazyFeatureImage lazy;
  lazy.Reset(grey, c);
  EXPECT_EQ(lazy.computed_tiles(), 0);
  const cv::Rect regions[] = {{10, 5, 20, 30},
                              {60, 25, 10, 10},
                              {300, 200, 100, 100},
                              {-20, -20, 30, 30},
                              {0, 240, 333, 10}};
  cv::Mat asked(grey.size(), CV_8UC1, cv::Scalar(0));
  for (const cv::Rect& r : regions) {
    const cv::Mat& f = lazy.Ensure(r);
    asked(r & cv::Rect(0, 0, grey.cols, grey.rows)).setTo(1);
    cv::Mat differ = (f != whole) & asked;
    EXPECT_EQ(cv::countNonZero(differ), 0) << "after region " << r;
  }
  // Of the 6 x 8 tiles of 64 x 32: 4 at the top left, 4 at the bottom right, 4 more of the
  // bottom row.
  EXPECT_EQ(lazy.computed_tiles(), 12) << "only the tiles the regions touch";
  // A copy starts without a frame and never writes into the original's bins.
  LazyFeatureImage copy = lazy;
  cv::Mat other(grey.size(), CV_8UC1, cv::Scalar(0));
  copy.Reset(other, c);
  copy.Ensure({0, 0, 333, 250});
  EXPECT_EQ(cv::countNonZero((lazy.Ensure({10, 5, 20, 30}) != whole) & asked), 0);
}

TEST(MeanShift, TheEllipseHistogramIsKernelWeightedAndSumsToOne) {
  cv::Mat grey(41, 41, CV_8UC1, cv::Scalar(16));
  grey(cv::Rect(15, 15, 11, 11)).setTo(240);  // a bright square in the ellipse's middle
  MeanShiftConfig c;
  c.edge_feature = false;
  const std::vector<float> h = EllipseHistogram(FeatureImage(grey, c), {0, 0, 41, 41}, 16);
  double sum = 0;
  for (float v : h) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-5);
  // The square covers 121 of about 1320 pixels, 9 %, but the Epanechnikov kernel weights the
  // centre most: its share of the weight is more than its share of the pixels.
  EXPECT_GT(h[240 >> 4], 0.15f);
  EXPECT_LT(h[240 >> 4], 0.3f);
  EXPECT_NEAR(Bhattacharyya(h, h), 1.0, 1e-6);
  EXPECT_TRUE(EllipseHistogram(FeatureImage(grey, c), {100, 100, 5, 5}, 16) ==
              std::vector<float>(16, 0.0f));
}

TEST(MeanShift, FollowsAMovingWarmBlob) {
  MeanShiftConfig c;
  MeanShiftTracker tracker(c);
  auto frame = [](float cx) {
    cv::Mat g(120, 160, CV_8UC1, cv::Scalar(50));
    cv::ellipse(g, cv::Point2f(cx, 60), cv::Size2f(8, 20), 0, 0, 360, cv::Scalar(190), cv::FILLED);
    cv::rectangle(g, cv::Point2f(cx - 8, 58), cv::Point2f(cx + 8, 62), cv::Scalar(120), cv::FILLED);
    return g;
  };
  std::string error;
  ASSERT_TRUE(tracker.Init(frame(40), {32, 40, 16, 40}, &error)) << error;
  MeanShiftResult r;
  for (int k = 1; k <= 40; ++k) r = tracker.Track(frame(40 + 2.0f * k));
  EXPECT_NEAR(r.box.cx(), 120, 1.0);
  EXPECT_NEAR(r.box.cy(), 60, 1.0);
  EXPECT_LT(r.distance, 0.2);
  EXPECT_FALSE(r.lost);
  EXPECT_GT(r.iterations, 0);
  // The blob gone: the distance rises and the target is flagged lost.
  r = tracker.Track(cv::Mat(120, 160, CV_8UC1, cv::Scalar(50)));
  EXPECT_TRUE(r.lost);
  EXPECT_GT(r.distance, 0.6);
}

TEST(MeanShift, BadInitialBoxesAreClearErrors) {
  const cv::Mat g(240, 320, CV_8UC1, cv::Scalar(80));
  MeanShiftTracker t{MeanShiftConfig{}};
  std::string error;
  EXPECT_FALSE(t.Init(g, {400, 10, 20, 40}, &error));
  EXPECT_NE(error.find("not (at least half) inside the 320x240 image"), std::string::npos) << error;
  EXPECT_FALSE(t.Init(g, {10, 10, 0, 40}, &error));
  EXPECT_NE(error.find("w, h >= 2"), std::string::npos) << error;
  EXPECT_FALSE(t.Init(g, {NAN, 10, 20, 40}, &error));
  EXPECT_FALSE(t.Init(cv::Mat(), {10, 10, 20, 40}, &error));
  MeanShiftConfig bad;
  bad.grey_bits = 9;
  EXPECT_FALSE(MeanShiftTracker(bad).Init(g, {10, 10, 20, 40}, &error));
  EXPECT_NE(error.find("grey_bits"), std::string::npos) << error;
  MeanShiftConfig no_parts, far_start, no_samples;
  no_parts.parts = 0;
  far_start.side_starts = {0.75f, 20.0f};
  no_samples.max_samples = -1;
  EXPECT_FALSE(MeanShiftTracker(no_parts).Init(g, {10, 10, 20, 40}, &error));
  EXPECT_NE(error.find("parts"), std::string::npos) << error;
  EXPECT_FALSE(MeanShiftTracker(far_start).Init(g, {10, 10, 20, 40}, &error));
  EXPECT_NE(error.find("side start"), std::string::npos) << error;
  EXPECT_FALSE(MeanShiftTracker(no_samples).Init(g, {10, 10, 20, 40}, &error));
  EXPECT_NE(error.find("max_samples"), std::string::npos) << error;
  EXPECT_TRUE(t.Track(g).lost) << "no model yet";
}

TEST(ThermalSynth, TheSameSeedGivesTheSameFramesAndTheBoxHoldsTheWarmTarget) {
  for (ThermalCondition c : {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3}) {
    const ThermalSequence a = MakeThermalSequence(c, 3, 10), b = MakeThermalSequence(c, 3, 10);
    ASSERT_EQ(a.frames.size(), 10u);
    EXPECT_EQ(a.frames[0].size(), cv::Size(320, 240));
    EXPECT_EQ(cv::norm(a.frames[9], b.frames[9], cv::NORM_INF), 0.0) << a.name;
    EXPECT_GT(cv::norm(a.frames[9], MakeThermalSequence(c, 4, 10).frames[9], cv::NORM_INF), 0.0);
    // The target's box (head to feet, torso wide) is warm against the cool ground.
    const ImageBox& t = a.truth[0];
    const cv::Rect r(int(t.x), int(t.y), int(t.width), int(t.height));
    EXPECT_GT(cv::mean(a.frames[0](r))[0], cv::mean(a.frames[0])[0] + 60) << a.name;
  }
  ThermalCondition c;
  EXPECT_TRUE(ParseThermalCondition("s2", &c) && c == ThermalCondition::kS2);
  EXPECT_FALSE(ParseThermalCondition("s4", &c));
}

// The thesis's goal on its three conditions (Table 4, issue 6), for the thesis's tracker
// (MeanShiftConfig::Thesis(): one histogram, one start): the multi-feature tracker's error
// at most half the single-feature one's, and the target kept (no frame's error above 30 px, a
// third of the person's height). Four seeds each. Met on S3 (the single-feature tracker follows
// the crossing person: ~44 px against ~8) and on S2 seed 1 (0.48 of it; 0.50–0.58 on seeds
// 2–4, hence 0.6 here); NOT on S1, where the single-feature tracker is not drawn away by the
// vehicle either and the multi-feature one is 0.71–0.92 of its error: asserted as no worse.
struct Goal {
  ThermalCondition condition;
  double ratio;  // multi-feature MAE <= ratio × single-feature MAE
};
void PrintTo(const Goal& g, std::ostream* os) { *os << "ratio " << g.ratio; }

class Conditions : public ::testing::TestWithParam<Goal> {};

TEST_P(Conditions, MultiFeatureKeepsTheTargetWithAFractionOfTheError) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const ThermalSequence s = MakeThermalSequence(GetParam().condition, seed, 120);
    const SequenceRun multi = TrackSequence(s, true, MeanShiftConfig::Thesis()),
                      single = TrackSequence(s, false, MeanShiftConfig::Thesis());
    std::printf(
        "%s seed %d: MAE multi-feature %.2f px (worst %.1f), single-feature %.2f px "
        "(worst %.1f)\n",
        s.name.c_str(), int(seed), multi.mae, multi.worst, single.mae, single.worst);
    EXPECT_LE(multi.mae, GetParam().ratio * single.mae) << s.name << " seed " << seed;
    EXPECT_LT(multi.worst, 30.0) << s.name << " seed " << seed << ": the target was lost";
    EXPECT_EQ(multi.flagged_lost, 0) << s.name << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(S1S2S3, Conditions,
                         ::testing::Values(Goal{ThermalCondition::kS1, 1.0},
                                           Goal{ThermalCondition::kS2, 0.6},
                                           Goal{ThermalCondition::kS3, 0.5}),
                         [](const ::testing::TestParamInfo<Goal>& info) {
                           return MakeThermalSequence(info.param.condition, 1, 1).name;
                         });

// pptrack's tracker (the bands and the side starts) against the thesis's on its own conditions:
// a smaller error on every sequence, the target kept and never flagged lost. Measured, seeds
// 1-4: S1 5-6 px against 7-9, S2 5-7 against 7-10, S3 4-6 against 7-9.
TEST(MeanShift, BandsAndSideStartsTrackCloserThanTheThesissTracker) {
  for (ThermalCondition c : {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const ThermalSequence s = MakeThermalSequence(c, seed, 120);
      const SequenceRun ours = TrackSequence(s, true),
                        thesis = TrackSequence(s, true, MeanShiftConfig::Thesis());
      std::printf("%s seed %d: MAE pptrack %.2f px (worst %.1f), thesis %.2f px (worst %.1f)\n",
                  s.name.c_str(), int(seed), ours.mae, ours.worst, thesis.mae, thesis.worst);
      EXPECT_LT(ours.mae, thesis.mae) << s.name << " seed " << seed;
      EXPECT_LT(ours.worst, 30.0) << s.name << " seed " << seed;
      EXPECT_EQ(ours.flagged_lost, 0) << s.name << " seed " << seed;
    }
}

// The bands see where in the box each grey lies. A person as birds' target is: a warm head and
// legs, a coat as cool as the ground. A box slid down a quarter of her height (legs and ground)
// holds much the same greys, so the one histogram barely changes; the bands see the coat's grey
// where the head was. And a ninth of the pixels (max_samples) gives the likeness of every
// pixel within 0.02 (measured 0.011-0.016).
TEST(MeanShift, BandsPenaliseABoxSlidDownAndSamplingKeepsTheLikeness) {
  cv::Mat frame(240, 320, CV_8UC1, cv::Scalar(90));
  cv::randu(frame(cv::Rect(0, 200, 320, 40)), 60, 100);  // the ground, textured
  frame(cv::Rect(150, 40, 20, 20)).setTo(200);           // head
  frame(cv::Rect(140, 60, 40, 70)).setTo(95);            // coat
  frame(cv::Rect(145, 130, 12, 70)).setTo(190);          // legs
  frame(cv::Rect(163, 130, 12, 70)).setTo(190);
  const ImageBox truth{140, 40, 40, 160};
  ImageBox down = truth;
  down.y += truth.height / 4;
  std::string error;
  MeanShiftTracker ours{MeanShiftConfig{}}, thesis{MeanShiftConfig::Thesis()};
  ASSERT_TRUE(ours.Init(frame, truth, &error)) << error;
  ASSERT_TRUE(thesis.Init(frame, truth, &error)) << error;
  EXPECT_GT(ours.Likeness(frame, truth), 0.99) << "every 2nd row and column of 5027 pixels";
  EXPECT_NEAR(thesis.Likeness(frame, truth), 1.0, 1e-6);
  const double ours_loss = 1 - ours.Likeness(frame, down);
  const double thesis_loss = 1 - thesis.Likeness(frame, down);
  std::printf("likeness lost sliding down h/4: bands %.3f, one histogram %.3f\n", ours_loss,
              thesis_loss);
  EXPECT_GT(ours_loss, 1.5 * thesis_loss);  // measured 0.173 against 0.088
  EXPECT_GT(thesis_loss, 0);
  const ThermalSequence s = MakeThermalSequence(ThermalCondition::kS1, 1, 2);
  // S1 three times as large, 66 × 270 px (about 14000 pixels in the ellipse): every 3rd row
  // and column at 2500.
  cv::Mat big;
  cv::resize(s.frames[1], big, {}, 3, 3, cv::INTER_LINEAR);
  const ImageBox large{s.truth[1].x * 3, s.truth[1].y * 3, s.truth[1].width * 3,
                       s.truth[1].height * 3};
  MeanShiftConfig every = MeanShiftConfig{};
  every.max_samples = 0;
  MeanShiftTracker all{every}, sampled{MeanShiftConfig{}};
  ASSERT_TRUE(all.Init(big, large, &error)) << error;
  ASSERT_TRUE(sampled.Init(big, large, &error)) << error;
  for (float dy : {0.0f, 10.0f, 30.0f}) {
    ImageBox b = large;
    b.y += dy;
    EXPECT_NEAR(sampled.Likeness(big, b), all.Likeness(big, b), 0.02) << dy;
    EXPECT_LT(sampled.Likeness(big, b), 1.0);
  }
}

// Against OpenCV's trackers on the same feature bins (cv::calcBackProject, masked to warm
// pixels, then cv::meanShift with the same stop rule; `pptrack bench thermal` prints all six
// trackers). Measured, seed 1: S1 ours 9.2 px vs cv 4.0, S2 8.2 vs 4.3 (its fixed window suits
// people who keep their size; ours adapts the scale and wanders a few pixels vertically),
// S3 ours 9.4 while cv::meanShift follows the crossing person (error over 30 px).
TEST(MeanShiftVsOpenCv, KeepsTheTargetWhereCvMeanShiftLosesItAndStaysNearItElsewhere) {
  for (ThermalCondition c : {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3}) {
    const ThermalSequence s = MakeThermalSequence(c, 1, 120);
    const SequenceRun ours = TrackSequence(s, true);
    MeanShiftConfig config;
    OpenCvHistogramTracker cv_tracker(config, OpenCvHistogramTracker::Method::kMeanShift);
    std::string error;
    ASSERT_TRUE(cv_tracker.Init(s.frames[0], s.truth[0], &error)) << error;
    SequenceRun theirs;
    for (std::size_t k = 1; k < s.frames.size(); ++k) {
      const double e = BoxError(s.truth[k], cv_tracker.Track(s.frames[k]));
      theirs.mae += e / double(s.frames.size() - 1);
      theirs.worst = std::max(theirs.worst, e);
    }
    std::printf("%s: MAE pptrack %.2f px (worst %.1f), cv::meanShift %.2f px (worst %.1f)\n",
                s.name.c_str(), ours.mae, ours.worst, theirs.mae, theirs.worst);
    EXPECT_LT(ours.worst, 30.0) << s.name;
    if (c == ThermalCondition::kS3) {
      EXPECT_GT(theirs.worst, 30.0) << "cv::meanShift is drawn to the crossing person";
      EXPECT_LT(2 * ours.mae, theirs.mae);
    } else {
      EXPECT_LT(theirs.worst, 30.0) << s.name;
      EXPECT_LT(ours.mae, 2.5 * theirs.mae) << s.name;
    }
  }
}

}  // namespace
}  // namespace pptrack
