// Body-pose recognition (thermal-tracking.txt §3.2): Hu moments of the silhouette, Mahalanobis
// distances to trained poses (Eq. 24), rejection; the pattern of the thesis's Table 2.
#include "people/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "pipeline/sim/pose_synth.hpp"

namespace pptrack {
namespace {

HuFeature FeatureOf(const cv::Mat& grey) {
  HuFeature h{};
  EXPECT_TRUE(ComputeHuFeature(ExtractSilhouette(grey), &h));
  return h;
}

const BodyPose kKnown[3] = {BodyPose::kY, BodyPose::kT, BodyPose::kLeftArmRaised};

// As the thesis trained: 5 repetitions of each pose by each of 5 people.
PoseModel TrainFivePeopleFiveTimes() {
  std::vector<std::string> labels;
  std::vector<HuFeature> features;
  for (BodyPose pose : kKnown)
    for (int person = 0; person < 5; ++person)
      for (int rep = 0; rep < 5; ++rep) {
        labels.push_back(PoseName(pose));
        features.push_back(FeatureOf(RenderPose(pose, person, 1000 + rep).grey));
      }
  PoseModel model;
  std::string error;
  EXPECT_TRUE(model.Train(labels, features, &error)) << error;
  return model;
}

TEST(Pose, HuFeaturesDoNotChangeWithPlaceAndSize) {
  const cv::Mat grey = RenderPose(BodyPose::kT, 2, 7).grey;
  cv::Mat moved(grey.size(), grey.type(), cv::Scalar(60)), big;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -30, 0, 1, 12);
  cv::warpAffine(grey, moved, shift, grey.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::resize(grey, big, cv::Size(), 2, 2, cv::INTER_LINEAR);
  const HuFeature a = FeatureOf(grey), b = FeatureOf(moved), c = FeatureOf(big);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(a[i], b[i], 0.01) << "h" << i + 1 << " after a shift";
    EXPECT_NEAR(a[i], c[i], 0.03) << "h" << i + 1 << " at twice the size";
  }
  HuFeature none;
  EXPECT_FALSE(
      ComputeHuFeature(ExtractSilhouette(cv::Mat(50, 50, CV_8UC1, cv::Scalar(90))), &none));
  EXPECT_FALSE(ComputeHuFeature({}, &none));
}

// Table 2's pattern on new repetitions (other seeds): each test pose's distance to its own
// model is far below its distances to the others; known poses are named right and a person
// with the arms down is rejected.
TEST(Pose, TheTrueModelIsFarNearerThanTheOthersAndUnknownPosesAreRejected) {
  const PoseModel model = TrainFivePeopleFiveTimes();
  ASSERT_EQ(model.classes().size(), 3u);
  for (int row = 0; row < 4; ++row) {
    const BodyPose pose = row < 3 ? kKnown[row] : BodyPose::kArmsDown;
    std::vector<double> mean(3, 0);
    int named = 0, rejected = 0;
    for (int person = 0; person < 5; ++person)
      for (int rep = 0; rep < 5; ++rep) {
        const PoseMatch m = model.Classify(FeatureOf(RenderPose(pose, person, 2000 + rep).grey));
        for (int c = 0; c < 3; ++c) mean[c] += m.distances[std::size_t(c)] / 25;
        named += m.name == PoseName(pose);
        rejected += m.name.empty();
      }
    std::printf("%-16s %10.1f %10.1f %10.1f  named %d rejected %d of 25\n", PoseName(pose), mean[0],
                mean[1], mean[2], named, rejected);
    if (row < 3) {
      for (int c = 0; c < 3; ++c) {
        if (c != row) {
          EXPECT_LT(5 * mean[std::size_t(row)], mean[std::size_t(c)]) << PoseName(pose);
        }
      }
      EXPECT_GE(named, 23) << PoseName(pose);
    } else {
      EXPECT_GE(rejected, 20) << "arms down is no trained pose";
    }
  }
}

TEST(Pose, TrainingNeedsEnoughSamplesAndTheModelSurvivesAFile) {
  std::string error;
  PoseModel small;
  std::vector<HuFeature> f(7, HuFeature{0.4, 0.2, 0.1, 0.02, 0.01, 0.01, 0.0});
  EXPECT_FALSE(small.Train(std::vector<std::string>(7, "T"), f, &error));
  EXPECT_NE(error.find("at least 8"), std::string::npos) << error;
  EXPECT_FALSE(small.Train({"T"}, {}, &error));

  const PoseModel model = TrainFivePeopleFiveTimes();
  const std::string path = (std::filesystem::temp_directory_path() / "pptrack_poses.yml").string();
  ASSERT_TRUE(model.Save(path, &error)) << error;
  PoseModel loaded;
  ASSERT_TRUE(loaded.Load(path, &error)) << error;
  const HuFeature x = FeatureOf(RenderPose(BodyPose::kY, 3, 99).grey);
  const PoseMatch a = model.Classify(x), b = loaded.Classify(x);
  EXPECT_EQ(a.name, "Y");
  EXPECT_EQ(b.name, a.name);
  EXPECT_NEAR(b.distance, a.distance, 1e-6 * (1 + a.distance));
  std::ofstream(path) << "%YAML:1.0\n---\npptrack_pose_model: 2\n";
  EXPECT_FALSE(loaded.Load(path, &error));
  EXPECT_NE(error.find("version 1"), std::string::npos) << error;
  std::ofstream(path) << "garbage {[";
  EXPECT_FALSE(loaded.Load(path, &error));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pptrack
