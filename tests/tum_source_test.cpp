// The TUM RGB-D layout, written from the simulator's frames (depth × 5000 in 16-bit PNGs, colour
// PNGs a few ms apart) and read back as pptrack reads public recordings.
#include "pipeline/open_source.hpp"
#include "pipeline/io/tum_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "pipeline/people_detector.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/source.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

class TumSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /  // one per test: CTest runs them in parallel
           ("tum_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "rgb");
    fs::create_directories(dir_ / "depth");
    std::string error;
    auto sim = Simulator::Create("normal", SimOptions{}, &error);
    ASSERT_TRUE(sim) << error;
    std::ofstream depth_txt(dir_ / "depth.txt"), rgb_txt(dir_ / "rgb.txt");
    depth_txt << "# depth maps\n# file: 'simulated'\n# timestamp filename\n";
    rgb_txt << "# color images\n# timestamp filename\n";
    std::vector<GroundTruth> gt;
    for (int k = 0; k < 3; ++k) {
      Frame f;
      ASSERT_TRUE(sim->Next(&f, &gt));
      frames_.push_back(f);
      const Cloud& c = *f.cloud;
      cv::Mat depth(int(c.height), int(c.width), CV_16UC1),
          bgr(int(c.height), int(c.width), CV_8UC3);
      for (int v = 0; v < depth.rows; ++v)
        for (int u = 0; u < depth.cols; ++u) {
          const PointT& p = c(u, v);
          depth.at<std::uint16_t>(v, u) =
              std::isfinite(p.z) ? std::uint16_t(std::lround(p.z * 5000.0)) : 0;
          bgr.at<cv::Vec3b>(v, u) = {p.b, p.g, p.r};
        }
      const double t = 1305031102.175304 + k / 30.0;
      char name[64];
      std::snprintf(name, sizeof(name), "%.6f.png", t);
      ASSERT_TRUE(cv::imwrite((dir_ / "depth" / name).string(), depth));
      depth_txt << std::fixed << t << " depth/" << name << "\n";
      stamps_.push_back(t);
      if (k == 2) continue;  // the last colour image is missing: that frame has no colour
      std::snprintf(name, sizeof(name), "%.6f.png", t + 0.008);
      ASSERT_TRUE(cv::imwrite((dir_ / "rgb" / name).string(), bgr));
      rgb_txt << std::fixed << t + 0.008 << " rgb/" << name << "\n";
    }
  }
  fs::path dir_;
  std::vector<Frame> frames_;
  std::vector<double> stamps_;
};

TEST_F(TumSourceTest, ReadsTheSequenceAsOrganizedColourCloudsAtTheDepthStamps) {
  std::string error;
  auto source = OpenSource(dir_.string(), CameraIntrinsics{}, 30.0, &error);
  ASSERT_TRUE(source) << error;
  ASSERT_EQ(source->size(), std::optional<std::size_t>(3));
  for (int k = 0; k < 3; ++k) {
    Frame f;
    ASSERT_EQ(source->Next(&f, &error), FrameSource::Status::kFrame) << error;
    EXPECT_DOUBLE_EQ(f.stamp_s, stamps_[k]);
    EXPECT_EQ(f.has_color, k < 2);
    ASSERT_EQ(f.cloud->width, 640u);
    ASSERT_EQ(f.cloud->height, 480u);
    const Cloud& want = *frames_[k].cloud;
    int compared = 0;
    for (std::size_t i = 0; i < want.size(); i += 97) {
      const PointT &a = want[i], &b = (*f.cloud)[i];
      ASSERT_EQ(std::isfinite(a.z), std::isfinite(b.z)) << i;
      if (!std::isfinite(a.z)) continue;
      EXPECT_NEAR(b.z, a.z, 0.5 / 5000 + 1e-6);  // depth quantised to 0.2 mm
      EXPECT_NEAR(b.x, a.x, 1e-3f * a.z);
      EXPECT_NEAR(b.y, a.y, 1e-3f * a.z);
      if (f.has_color) {
        EXPECT_EQ(int(b.r) * 65536 + b.g * 256 + b.b, a.r * 65536 + a.g * 256 + a.b);
      }
      ++compared;
    }
    EXPECT_GT(compared, 1000);
  }
  Frame f;
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kEnd);
}

TEST_F(TumSourceTest, ThePersonInItIsDetected) {
  std::string error;
  auto source = OpenSource(dir_.string(), CameraIntrinsics{}, 30.0, &error);
  ASSERT_TRUE(source) << error;
  auto detector = PeopleDetector::Create(PipelineConfig{}, &error);
  ASSERT_TRUE(detector) << error;
  Frame f;
  ASSERT_EQ(source->Next(&f, &error), FrameSource::Status::kFrame);
  const DetectionResult from_tum = detector->Detect(f);
  ASSERT_TRUE(from_tum.ok) << from_tum.error;
  EXPECT_EQ(from_tum.people.size(), 1u);
}

TEST_F(TumSourceTest, BadSequencesAreNamed) {
  std::string error;
  std::ofstream(dir_ / "depth.txt", std::ios::app) << "1305031103 depth/x.png extra\n";
  EXPECT_FALSE(OpenSource(dir_.string(), CameraIntrinsics{}, 30.0, &error));
  EXPECT_NE(error.find("depth.txt:7: expected 'timestamp filename'"), std::string::npos) << error;

  fs::remove(dir_ / "depth.txt");
  std::ofstream(dir_ / "depth.txt") << "1 depth/eight_bit.png\n2 depth/missing.png\n";
  cv::imwrite((dir_ / "depth" / "eight_bit.png").string(), cv::Mat(480, 640, CV_8UC1, 7));
  auto source = OpenSource(dir_.string(), CameraIntrinsics{}, 30.0, &error);
  ASSERT_TRUE(source) << error;
  Frame f;
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kError);
  EXPECT_NE(error.find("eight_bit.png: a depth image is a 16-bit"), std::string::npos) << error;
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kError);  // the source goes on
  EXPECT_NE(error.find("missing.png: cannot read the depth image"), std::string::npos) << error;

  CameraIntrinsics qvga;
  qvga.width = 320;
  qvga.height = 240;
  fs::remove(dir_ / "depth.txt");
  std::ofstream(dir_ / "depth.txt")
      << std::fixed << stamps_[0] << " depth/" << std::fixed
      << fs::directory_iterator(dir_ / "depth")->path().filename().string() << "\n";
  source = OpenSource(dir_.string(), qvga, 30.0, &error);
  ASSERT_TRUE(source) << error;
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kError);
  EXPECT_NE(error.find("the intrinsics are for 320x240 (give --intrinsics"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace pptrack
