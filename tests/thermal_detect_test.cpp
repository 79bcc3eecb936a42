// People in thermal images (thermal-tracking.txt §3.1): warm regions, the Haar cascade, IoU
// matching, Pascal VOC boxes; measured on the real LLVIP frames when present.
#include "people/thermal_detect.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "pipeline/sim/thermal_synth.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

TEST(ThermalDetect, IouAndOneToOneMatching) {
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0);
  // Two detections on one person: one true positive, one false positive; a missed person.
  const std::vector<ImageBox> truth{{0, 0, 10, 20}, {100, 0, 10, 20}};
  const DetectionScore s = ScoreDetections(truth, {{1, 0, 10, 20}, {0, 1, 10, 20}, {50, 50, 5, 5}});
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.false_positives, 2);
  EXPECT_EQ(s.false_negatives, 1);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
  // The best IoU is matched first: the detection that fits B better is not spent on A.
  const DetectionScore g = ScoreDetections({{0, 0, 10, 10}, {6, 0, 10, 10}}, {{5, 0, 10, 10}}, 0.3);
  EXPECT_EQ(g.true_positives, 1);
  EXPECT_EQ(ScoreDetections({}, {}).precision(), 1.0);
}

TEST(ThermalDetect, WarmRegionsFindBothPeopleOfASyntheticFrameAndNotTheLamp) {
  // S2's first frame: one person; its lamp is a warm disc, round, not person-shaped.
  const ThermalSequence s2 = MakeThermalSequence(ThermalCondition::kS2, 1, 2);
  const std::vector<ImageBox> found = DetectWarmRegions(s2.frames[0], WarmRegionConfig{});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_GE(IntersectionOverUnion(found[0], s2.truth[0]), 0.5);
  // S3's first frame: two people apart.
  const ThermalSequence s3 = MakeThermalSequence(ThermalCondition::kS3, 1, 2);
  const std::vector<ImageBox> two = DetectWarmRegions(s3.frames[0], WarmRegionConfig{});
  const DetectionScore score = ScoreDetections({s3.truth[0], s3.other[0]}, two, 0.3);
  EXPECT_EQ(score.true_positives, 2) << two.size() << " regions";
  WarmRegionConfig bad;
  bad.min_height = 0.95f;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("min_height"), std::string::npos) << error;
}

TEST(ThermalDetect, VocBoxesAndTheirErrors) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pptrack_voc";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  const std::string ok = write(
      "ok.xml",
      "<annotation><object><name>person</name><bndbox><xmin>10</xmin><ymin>20</ymin>"
      "<xmax>30</xmax><ymax>80</ymax></bndbox></object><object><name>car</name><bndbox>"
      "<xmin>1</xmin><ymin>1</ymin><xmax>5</xmax><ymax>5</ymax></bndbox></object></annotation>");
  std::vector<ImageBox> boxes;
  std::string error;
  ASSERT_TRUE(ReadVocBoxes(ok, "person", &boxes, &error)) << error;
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].x, 10);
  EXPECT_EQ(boxes[0].height, 60);
  EXPECT_FALSE(ReadVocBoxes(write("nan.xml",
                                  "<annotation><object><name>person</name><bndbox><xmin>a</xmin>"
                                  "</bndbox></object></annotation>"),
                            "person", &boxes, &error));
  EXPECT_NE(error.find("xmin"), std::string::npos) << error;
  EXPECT_FALSE(ReadVocBoxes(write("open.xml", "<annotation><object><name>person</name>"), "person",
                            &boxes, &error));
  EXPECT_NE(error.find("not closed"), std::string::npos) << error;
  EXPECT_FALSE(ReadVocBoxes(write("other.xml", "hello"), "person", &boxes, &error));
  EXPECT_FALSE(ReadVocBoxes((dir / "absent.xml").string(), "person", &boxes, &error));
  std::filesystem::remove_all(dir);
}

TEST(ThermalDetect, ACascadeThatIsNotThereOrNotACascadeIsAnError) {
  std::string error;
  EXPECT_EQ(CascadePeopleDetector::Load("/nonexistent/cascade.xml", &error), nullptr);
  EXPECT_NE(error.find("not found"), std::string::npos) << error;
  const std::string junk = (std::filesystem::temp_directory_path() / "pptrack_junk.xml").string();
  std::ofstream(junk) << "<opencv_storage><x>1</x></opencv_storage>";
  EXPECT_EQ(CascadePeopleDetector::Load(junk, &error), nullptr);
  EXPECT_NE(error.find("not a cascade"), std::string::npos) << error;
  std::filesystem::remove(junk);
}

// Both detectors on the 100 real LLVIP night frames (439 people). Measured: warm regions
// P 0.672, R 0.601; the visible-light full-body cascade finds none of them (it was trained on
// daylight pedestrians; the thesis trained its own on 700 thermal crops: --cascade FILE).
TEST(ThermalDetectLlvip, WarmRegionsFindMostPeopleAndTheStockCascadeRuns) {
  PPTRACK_REQUIRE_DATA(dir, "thermal/llvip/annotations");
  const std::string root = dir.substr(0, dir.size() - std::string("/annotations").size());
  std::unique_ptr<CascadePeopleDetector> cascade;
  std::string error;
  const std::string xml = DefaultFullBodyCascade();
  if (!xml.empty()) cascade = CascadePeopleDetector::Load(xml, &error);
  DetectionScore warm, haar;
  int frames = 0;
  for (int i = 1; i <= 100; ++i) {
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%06d", 10000 + i);
    const cv::Mat grey = cv::imread(root + "/ir/" + stem + ".jpg", cv::IMREAD_GRAYSCALE);
    std::vector<ImageBox> truth;
    if (grey.empty()) continue;
    ASSERT_TRUE(ReadVocBoxes(root + "/annotations/" + stem + ".xml", "person", &truth, &error))
        << error;
    ++frames;
    warm += ScoreDetections(truth, DetectWarmRegions(grey, WarmRegionConfig{}));
    if (cascade && i % 10 == 1) haar += ScoreDetections(truth, cascade->Detect(grey));
  }
  ASSERT_EQ(frames, 100);
  std::printf("LLVIP warm regions: P %.3f R %.3f; cascade (every 10th frame): P %.3f R %.3f\n",
              warm.precision(), warm.recall(), haar.precision(), haar.recall());
  EXPECT_EQ(warm.true_positives + warm.false_negatives, 439);
  EXPECT_GE(warm.precision(), 0.6);
  EXPECT_GE(warm.recall(), 0.55);
  if (cascade) {
    EXPECT_GT(haar.true_positives + haar.false_negatives, 0) << "cascade not run";
  }
}

}  // namespace
}  // namespace pptrack
