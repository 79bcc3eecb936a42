#include "people/hog_classifier.hpp"

#include <gtest/gtest.h>
#include <pcl/people/person_classifier.h>

#include <cmath>
#include <fstream>

#include "pipeline/io/pcd_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

TEST(HogSimilarity, Eq18OnPclScale) {
  const HogBounds b = DefaultHogBounds(HogClassifierKind::kPcl);
  EXPECT_DOUBLE_EQ(b.min_confidence, -1.5);
  EXPECT_DOUBLE_EQ(b.max_confidence, 2.0);
  EXPECT_DOUBLE_EQ(HogSimilarity(-1.5, b), 0.0);
  EXPECT_DOUBLE_EQ(HogSimilarity(2.0, b), 1.0);
  EXPECT_DOUBLE_EQ(HogSimilarity(0.25, b), 0.5);
  EXPECT_NEAR(HogSimilarity(0.95, b), 0.70, 1e-12);  // the paper's ~0.7 for a standing person
  EXPECT_DOUBLE_EQ(HogSimilarity(5.0, b), 1.0);
  EXPECT_DOUBLE_EQ(HogSimilarity(-7.0, b), 0.0);
  EXPECT_TRUE(std::isnan(HogSimilarity(std::nan(""), b)));
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string CreateError(const std::string& svm_path) {
  HogConfig cfg;
  cfg.kind = HogClassifierKind::kPcl;
  cfg.svm_path = svm_path;
  std::string error;
  EXPECT_EQ(HogClassifier::Create(cfg, &error), nullptr);
  return error;
}

TEST(PclHogClassifier, BadSvmFilesAreNamedErrors) {
  EXPECT_NE(CreateError("/nonexistent/svm.yaml").find("cannot open"), std::string::npos);
  const std::string junk = WriteFile("junk.yaml", "hello\nworld\n");
  EXPECT_NE(CreateError(junk).find(junk + ": malformed SVM file"), std::string::npos);
  const std::string short_w = WriteFile(
      "short.yaml", "window_height: 128\nwindow_width: 64\nb: 1.0\nweights: [0.1, 0.2]\n");
  EXPECT_NE(CreateError(short_w).find("2 weights"), std::string::npos);
  const std::string bad_num =
      WriteFile("nan.yaml", "window_height: 128\nwindow_width: 64\nb: 1.0\nweights: [0.1, x]\n");
  EXPECT_NE(CreateError(bad_num).find("not a number"), std::string::npos);
  const std::string window =
      WriteFile("win.yaml", "window_height: 96\nwindow_width: 48\nb: 1.0\nweights: [0.1]\n");
  EXPECT_NE(CreateError(window).find("64x128"), std::string::npos);
  HogConfig none;
  none.kind = HogClassifierKind::kPcl;
  std::string error;
  EXPECT_EQ(HogClassifier::Create(none, &error), nullptr);
  EXPECT_NE(error.find("--svm"), std::string::npos);
}

// pptrack hands PCL's classifier only the box it reads; the score must be the one PCL computes on
// the whole frame — inside the image and across its borders.
TEST(PclHogClassifier, SameScoreAsPclOnTheWholeImage) {
  PPTRACK_REQUIRE_DATA(svm, "pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  Frame f;
  std::string error;
  ASSERT_TRUE(LoadPcdFrame(pcd, CameraIntrinsics{}, &f, &error)) << error;
  HogConfig cfg;
  cfg.kind = HogClassifierKind::kPcl;
  cfg.svm_path = svm;
  const auto ours = HogClassifier::Create(cfg, &error);
  ASSERT_TRUE(ours) << error;

  pcl::people::PersonClassifier<pcl::RGB> theirs;
  ASSERT_TRUE(theirs.loadSVMFromFile(svm));
  auto full = pcl::make_shared<pcl::PointCloud<pcl::RGB>>(f.image.width, f.image.height);
  for (int v = 0; v < f.image.height; ++v)
    for (int u = 0; u < f.image.width; ++u) {
      (*full)(u, v).r = f.image.At(u, v)[0];
      (*full)(u, v).g = f.image.At(u, v)[1];
      (*full)(u, v).b = f.image.At(u, v)[2];
    }
  int compared = 0;
  for (float cx : {-40.5f, 100.0f, 319.5f, 600.25f, 700.0f}) {
    for (float h : {80.0f, 300.0f, 520.0f}) {
      PersonCandidate p;
      p.center_px = {cx, 250.3f};
      p.top_px = {cx, 250.3f - h / 2};
      p.bottom_px = {cx, 250.3f + h / 2};
      const double a = ours->Score(f.image, p);
      const double b = theirs.evaluate(h, cx, 250.3f, full);
      ASSERT_NEAR(a, b, 1e-6) << "box centre " << cx << ", height " << h;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 15);
}

TEST(OpenCvHogClassifier, EmptyBoxOrImageGivesNaN) {  // and pptrack's, the same search
  for (const auto& c :
       {MakeOpenCvHogClassifier(HogConfig{}), MakePptrackHogClassifier(HogConfig{})}) {
    PersonCandidate p;  // zero-height box
    RgbImage img{64, 128, std::vector<std::uint8_t>(64 * 128 * 3, 128)};
    EXPECT_TRUE(std::isnan(c->Score(img, p)));
    p.top_px = {32, 10};
    p.bottom_px = {32, 110};
    p.center_px = {32, 60};
    EXPECT_TRUE(std::isnan(c->Score(RgbImage{}, p)));
    EXPECT_TRUE(std::isfinite(c->Score(img, p)));
  }
}

TEST(HogConfig, Validation) {
  HogConfig c;
  std::string error;
  EXPECT_TRUE(c.IsValid(&error));
  c.scales = {};
  EXPECT_FALSE(c.IsValid(&error));
  c = HogConfig{};
  c.stride_px = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("stride_px"), std::string::npos);
}

}  // namespace
}  // namespace pptrack
