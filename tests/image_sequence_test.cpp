// Image sequences as real sets lay them out: images in DIR/, DIR/img/ or DIR/img1/ (MOT), and
// ground truth whose NaN rows mean "not visible" and whose file may end in a blank line; VOT's
// groundtruth.txt with polygons, on its birds sequence.
#include "pipeline/io/image_sequence.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

class ImageSequenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("seq_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  /// `n` grey frames in dir_/sub (sub empty: dir_ itself).
  void Frames(const std::string& sub, int n) {
    const fs::path d = sub.empty() ? dir_ : dir_ / sub;
    fs::create_directories(d);
    for (int i = 0; i < n; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", i + 1);
      cv::imwrite((d / name).string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(10 * i)));
    }
  }
  void Truth(const std::string& text) { std::ofstream(dir_ / "groundtruth_rect.txt") << text; }
  std::unique_ptr<ImageSequence> Open(std::string* error) {
    return ImageSequence::Open(dir_.string(), GreyScaling{}, error);
  }
  fs::path dir_;
};

TEST_F(ImageSequenceTest, FindsTheImagesOfAMotSequenceInImg1) {
  Frames("img1", 3);
  std::string error;
  auto seq = Open(&error);
  ASSERT_TRUE(seq) << error;
  EXPECT_EQ(seq->size(), 3u);
  EXPECT_NE(seq->file(0).find("img1"), std::string::npos);
}

TEST_F(ImageSequenceTest, NanRowsAreFramesWithoutTheTargetAndATrailingBlankLineIsFine) {
  Frames("img", 4);
  Truth("1,2,3,4\nNaN,NaN,NaN,NaN\nnan nan nan nan\n5,6,7,8\n\n");
  std::string error;
  auto seq = Open(&error);
  ASSERT_TRUE(seq) << error;
  ASSERT_EQ(seq->truth().size(), 4u);
  EXPECT_FALSE(seq->truth()[0].empty());
  EXPECT_TRUE(seq->truth()[1].empty());
  EXPECT_TRUE(seq->truth()[2].empty());
  EXPECT_EQ(seq->truth()[3].x, 5.0f);
  // A row half NaN, or a blank line between boxes (it would shift every later frame), is not.
  Truth("1,2,3,4\nNaN,2,3,4\n1,2,3,4\n1,2,3,4\n");
  EXPECT_FALSE(Open(&error));
  EXPECT_NE(error.find("groundtruth_rect.txt:2: expected x,y,w,h"), std::string::npos) << error;
  Truth("1,2,3,4\n\n1,2,3,4\n1,2,3,4\n1,2,3,4\n");
  EXPECT_FALSE(Open(&error));
  EXPECT_NE(error.find("groundtruth_rect.txt:2: a blank line between boxes"), std::string::npos)
      << error;
}

// VOT's groundtruth.txt: 8 numbers, the corners of a polygon, read as their bounding box; 4 are
// a box as in OTB's file; 8 NaN: not visible; any other count names the line.
TEST_F(ImageSequenceTest, VotPolygonsAreReadAsTheirBoundingBoxes) {
  Frames("img", 3);
  std::ofstream(dir_ / "groundtruth.txt")
      << "10,50,12,20,40,22,38,52\n1,2,3,4\nnan,nan,nan,nan,nan,nan,nan,nan\n";
  std::string error;
  auto seq = Open(&error);
  ASSERT_TRUE(seq) << error;
  ASSERT_EQ(seq->truth().size(), 3u);
  const ImageBox& b = seq->truth()[0];  // a slightly rotated quadrilateral
  EXPECT_FLOAT_EQ(b.x, 10);
  EXPECT_FLOAT_EQ(b.y, 20);
  EXPECT_FLOAT_EQ(b.width, 30);
  EXPECT_FLOAT_EQ(b.height, 32);
  EXPECT_FLOAT_EQ(seq->truth()[1].width, 3);
  EXPECT_TRUE(seq->truth()[2].empty());
  std::ofstream(dir_ / "groundtruth.txt") << "1,2,3,4\n1,2,3,4,5,6\n1,2,3,4\n";
  EXPECT_FALSE(Open(&error));
  EXPECT_NE(error.find("groundtruth.txt:2: expected x,y,w,h (4 numbers) or a VOT polygon"),
            std::string::npos)
      << error;
  // OTB's file wins when both are there.
  Truth("5,6,7,8\n5,6,7,8\n5,6,7,8\n");
  seq = Open(&error);
  ASSERT_TRUE(seq) << error;
  EXPECT_FLOAT_EQ(seq->truth()[0].x, 5);
}

// The real VOT-TIR "birds": 270 frames, one polygon each; the first is the box the trackers
// start from (corners 337.6477,289.8474 … 381.9343,130.8871).
TEST(ImageSequenceVot, BirdsHasOneBoxPerFrame) {
  PPTRACK_REQUIRE_DATA(gt, "thermal/vot-tir-birds/groundtruth.txt");
  std::string error;
  auto seq = ImageSequence::Open(fs::path(gt).parent_path().string(), GreyScaling{}, &error);
  ASSERT_TRUE(seq) << error;
  ASSERT_EQ(seq->size(), 270u);
  ASSERT_EQ(seq->truth().size(), 270u);
  const ImageBox& b = seq->truth()[0];
  EXPECT_NEAR(b.x, 337.6477, 1e-3);
  EXPECT_NEAR(b.y, 130.8871, 1e-3);
  EXPECT_NEAR(b.width, 381.9343 - 337.6477, 1e-3);
  EXPECT_NEAR(b.height, 289.8474 - 130.8871, 1e-3);
  for (const ImageBox& t : seq->truth()) EXPECT_FALSE(t.empty());
}

}  // namespace
}  // namespace pptrack
