// The thermal branch as an image-space plugin (thermal-tracking.txt Fig. 3): lock-on by pose,
// tracking, searching again, map positions through a floor homography.
#include "pipeline/plugins/thermal_plugin.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "pipeline/sim/pose_synth.hpp"

namespace pptrack {
namespace {

PoseModel TrainedPoses() {
  std::vector<std::string> labels;
  std::vector<HuFeature> features;
  for (BodyPose pose : {BodyPose::kY, BodyPose::kT, BodyPose::kLeftArmRaised})
    for (int person = 0; person < 5; ++person)
      for (int rep = 0; rep < 5; ++rep) {
        HuFeature h;
        EXPECT_TRUE(
            ComputeHuFeature(ExtractSilhouette(RenderPose(pose, person, 1000 + rep).grey), &h));
        labels.push_back(PoseName(pose));
        features.push_back(h);
      }
  PoseModel m;
  std::string error;
  EXPECT_TRUE(m.Train(labels, features, &error)) << error;
  return m;
}

struct PluginRun {
  int lock_frame = -1, hits_truth = 0, hits_other = 0, tracked = 0;
};

PluginRun RunPlugin(ThermalPlugin* plugin, const ThermalSequence& s) {
  PluginRun run;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    ImageResult r;
    std::string error;
    EXPECT_TRUE(plugin->Process({double(i) / 30, s.frames[i]}, &r, &error)) << error;
    if (r.tracks.empty()) continue;
    if (run.lock_frame < 0) run.lock_frame = int(i);
    ++run.tracked;
    run.hits_truth += IntersectionOverUnion(r.tracks[0].box, s.truth[i]) >= 0.5;
    run.hits_other += IntersectionOverUnion(r.tracks[0].box, s.other[i]) >= 0.5;
  }
  return run;
}

// Three people: B shows "T", C shows "Y", A walks by. Asked for "T" the plugin locks on to B
// in the first frame and keeps it, through A walking past in front; asked for "Y", C.
TEST(ThermalPlugin, LocksOnToThePersonShowingThePoseAndTracksThem) {
  const PoseModel poses = TrainedPoses();
  const ThermalSequence s = MakeLockOnSequence(1, 60);
  ThermalPluginConfig c;
  c.lock_on = LockOn::kPose;
  c.pose = "T";
  ThermalPlugin t(c, &poses);
  const PluginRun rt = RunPlugin(&t, s);
  EXPECT_EQ(rt.lock_frame, 0);
  EXPECT_EQ(t.lock_count(), 1);
  EXPECT_EQ(rt.tracked, 60);
  EXPECT_GE(rt.hits_truth, 57) << "IoU >= 0.5 with the target in 95 % of the frames";
  c.pose = "Y";
  ThermalPlugin y(c, &poses);
  const PluginRun ry = RunPlugin(&y, s);
  EXPECT_EQ(ry.lock_frame, 0);
  EXPECT_GE(ry.hits_other, 57) << "the person showing Y";
  EXPECT_EQ(ry.hits_truth, 0);
  // Nobody shows "left arm raised": the plugin keeps searching, reporting who it sees.
  c.pose = "left_arm_raised";
  ThermalPlugin none(c, &poses);
  ImageResult r;
  std::string error;
  ASSERT_TRUE(none.Process({0, s.frames[0]}, &r, &error)) << error;
  EXPECT_EQ(r.state, "searching");
  EXPECT_TRUE(r.tracks.empty());
  ASSERT_EQ(r.detections.size(), 3u);
  int t_label = 0, y_label = 0;
  for (const ImageDetection& d : r.detections) t_label += d.label == "T", y_label += d.label == "Y";
  EXPECT_EQ(t_label, 1);
  EXPECT_EQ(y_label, 1);
  EXPECT_EQ(RunPlugin(&none, s).tracked, 0);
}

// Lost (the frames go blank) for lost_frames in a row: searching again, then a new lock-on.
TEST(ThermalPlugin, SearchesAgainAfterTheTargetIsLostAndLocksOnAgain) {
  const ThermalSequence s = MakeLockOnSequence(2, 20);
  ThermalPluginConfig c;
  c.lock_on = LockOn::kFirstDetection;
  c.lost_frames = 3;
  ThermalPlugin plugin(c, nullptr);
  std::string error;
  ImageResult r;
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(plugin.Process({0, s.frames[std::size_t(i)]}, &r, &error));
  EXPECT_EQ(r.state, "tracking");
  const cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(70));
  std::vector<std::string> states;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(plugin.Process({0, blank}, &r, &error));
    states.push_back(r.state);
  }
  EXPECT_EQ(states, (std::vector<std::string>{"lost", "lost", "lost", "searching"}));
  ASSERT_TRUE(plugin.Process({0, s.frames[10]}, &r, &error));
  EXPECT_EQ(r.state, "locked");
  EXPECT_EQ(plugin.lock_count(), 2);
  // A frame it cannot use: an error, and the plugin goes on as before.
  EXPECT_FALSE(plugin.Process({0, cv::Mat()}, &r, &error));
  EXPECT_NE(error.find("empty or not 8-bit"), std::string::npos) << error;
  EXPECT_FALSE(plugin.Process({0, cv::Mat(240, 320, CV_16UC1, cv::Scalar(0))}, &r, &error));
  ASSERT_TRUE(plugin.Process({0, s.frames[11]}, &r, &error)) << error;
  EXPECT_EQ(r.state, "tracking");
  // Lock-on by pose without a model is refused.
  c.lock_on = LockOn::kPose;
  c.pose = "T";
  ThermalPlugin no_model(c, nullptr);
  EXPECT_FALSE(no_model.Process({0, s.frames[0]}, &r, &error));
  EXPECT_NE(error.find("pose model"), std::string::npos) << error;
}

TEST(FloorHomography, FitsFourPairsExactlyAndRefusesDegenerateOnes) {
  // A camera looking down at the floor: a trapezoid in the image is a 4 m x 3 m rectangle.
  const std::vector<cv::Point2f> image{{100, 400}, {540, 400}, {420, 200}, {220, 200}};
  const std::vector<cv::Point2f> map{{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  FloorHomography h;
  std::string error;
  ASSERT_TRUE(FloorHomography::Fit(image, map, &h, &error)) << error;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2f m = h.ToMap(image[i]);
    EXPECT_NEAR(m.x(), map[i].x, 1e-3);
    EXPECT_NEAR(m.y(), map[i].y, 1e-3);
  }
  // A box's floor contact point is its bottom centre.
  const Eigen::Vector2f c = h.ContactPoint({300, 300, 40, 100});
  const Eigen::Vector2f b = h.ToMap({320, 400});
  EXPECT_NEAR(c.x(), b.x(), 1e-5);
  EXPECT_NEAR(c.x(), 2.0f, 1e-3) << "the middle of the near edge";
  EXPECT_NEAR(c.y(), 0.0f, 1e-3);
  FloorHomography bad;
  EXPECT_FALSE(FloorHomography::Fit({image.begin(), image.begin() + 3},
                                    {map.begin(), map.begin() + 3}, &bad, &error));
  EXPECT_NE(error.find("at least 4"), std::string::npos) << error;
  EXPECT_FALSE(FloorHomography::Fit({{0, 0}, {1, 1}, {2, 2}, {3, 0}}, map, &bad, &error));
  EXPECT_NE(error.find("collinear"), std::string::npos) << error;
  EXPECT_FALSE(FloorHomography::Fit(image, {map.begin(), map.begin() + 3}, &bad, &error));
  EXPECT_FALSE(FloorHomography::Fit({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}},
                                    {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 2}}, &bad, &error));
}

TEST(ThermalPlugin, GivesMapPositionsWhenCalibrated) {
  const ThermalSequence s = MakeLockOnSequence(1, 3);
  ThermalPluginConfig c;
  c.lock_on = LockOn::kGivenBox;
  c.box = s.truth[0];
  ThermalPlugin plugin(c, nullptr);
  FloorHomography h(cv::Matx33d(0.01, 0, 0, 0, 0.02, 0, 0, 0, 1));  // 1 px = 1 cm across, 2 down
  plugin.set_calibration(h);
  ImageResult r;
  std::string error;
  ASSERT_TRUE(plugin.Process({0.5, s.frames[0]}, &r, &error)) << error;
  ASSERT_EQ(r.tracks.size(), 1u);
  ASSERT_TRUE(r.tracks[0].map.has_value());
  EXPECT_NEAR(r.tracks[0].map->x(), 0.01f * s.truth[0].cx(), 1e-4);
  EXPECT_NEAR(r.tracks[0].map->y(), 0.02f * (s.truth[0].y + s.truth[0].height), 1e-4);
  EXPECT_DOUBLE_EQ(r.stamp, 0.5);
}

}  // namespace
}  // namespace pptrack
