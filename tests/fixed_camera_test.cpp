// The fixed-camera branch (cooperative-surveillance.txt §2): MOG2 blobs with shadows removed,
// calibration files and floor positions; on OpenCV's vtest.avi and the MOT17-04 frames.
#include "pipeline/plugins/fixed_camera.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "people/thermal_detect.hpp"
#include "pipeline/report/mot_io.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

// A textured static scene, two people walking across and a shadow-like darker patch moving with
// one of them; camera noise.
cv::Mat Scene(int k, std::vector<ImageBox>* people, bool empty = false) {
  cv::Mat img(240, 320, CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(uchar(90 + (u * 7 + v * 3) % 40), uchar(120 + v / 4),
                                          uchar(100 + (u / 8 % 2) * 30));
  people->clear();
  if (empty) return img;
  const cv::Rect a(20 + 2 * k, 80, 18, 50), b(260 - 2 * k, 120, 20, 56);
  // The shadow of person a: the ground beside the feet, 40 % darker (MOG2 flags it a shadow).
  cv::Mat shadow = img(cv::Rect(a.x + 18, a.y + 40, 30, 10));
  shadow.convertTo(shadow, -1, 0.6);
  cv::rectangle(img, a, cv::Scalar(40, 40, 200), cv::FILLED);
  cv::rectangle(img, b, cv::Scalar(200, 60, 30), cv::FILLED);
  people->push_back({float(a.x), float(a.y), float(a.width), float(a.height)});
  people->push_back({float(b.x), float(b.y), float(b.width), float(b.height)});
  cv::Mat noise(img.size(), CV_8UC3);
  cv::randn(noise, 0, 2);
  img += noise;
  return img;
}

TEST(BlobDetector, FindsTheTwoMovingPeopleAndNotTheirShadowOrTheBackground) {
  cv::setRNGSeed(1);
  BlobDetector d(BlobConfig{});
  std::vector<ImageBox> people;
  // The empty scene first, as a camera sees it when it starts.
  for (int k = 0; k < 30; ++k) d.Apply(Scene(0, &people, true));
  int good = 0;
  for (int k = 0; k < 50; ++k) {  // (from frame 56 on they would overlap)
    const cv::Mat f = Scene(k, &people);
    const std::vector<ImageBox> blobs = d.Apply(f);
    const DetectionScore s = ScoreDetections(people, blobs, 0.5);
    good += s.true_positives == 2 && s.false_positives == 0;
  }
  EXPECT_GE(good, 48) << "of 50 frames: both people, nothing else (no shadow)";
  BlobConfig bad;
  bad.min_area = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(Calibration, ReadsCamerasFitsHomographiesAndNamesEveryProblem) {
  std::vector<CameraCalibration> cams;
  std::string error;
  const std::string good = WriteFile("pptrack_calib.yaml",
                                     "cameras:\n"
                                     "  - name: corner\n"
                                     "    pairs:\n"
                                     "      - [100, 400, 0, 0]\n"
                                     "      - [540, 400, 4, 0]\n"
                                     "      - [420, 200, 4, 3]\n"
                                     "      - [220, 200, 0, 3]\n"
                                     "  - name: door\n"
                                     "    pairs: [[0, 0, 0, 0], [10, 0, 1, 0], [10, 10, 1, 1], "
                                     "[0, 10, 0, 1], [5, 5, 0.5, 0.5]]\n");
  ASSERT_TRUE(ReadCalibration(good, &cams, &error)) << error;
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].name, "corner");
  const Eigen::Vector2f m = cams[0].homography.ToMap({420, 200});
  EXPECT_NEAR(m.x(), 4, 1e-3);
  EXPECT_NEAR(m.y(), 3, 1e-3);
  EXPECT_NEAR(cams[1].homography.ToMap({5, 5}).x(), 0.5, 1e-4);

  auto fails = [&](const std::string& text, const std::string& message) {
    EXPECT_FALSE(ReadCalibration(WriteFile("pptrack_bad.yaml", text), &cams, &error)) << text;
    EXPECT_NE(error.find(message), std::string::npos) << error;
  };
  fails("cameras:\n  - name: a\n    pairs: [[0,0,0,0],[1,0,1,0],[1,1,1,1]]\n", "at least 4");
  fails("cameras:\n  - name: a\n    pairs: [[0,0,0,0],[1,1,1,0],[2,2,1,1],[3,3,0,1]]\n",
        "collinear");
  fails("cameras:\n  - name: a\n    pairs: [[0,0,0,0],[1,0,x,0],[1,1,1,1],[0,1,0,1]]\n",
        "pair 2 is not 4 finite numbers");
  fails("cameras:\n  - name: a\n    pairs: [[0,0,0],[1,0,1,0],[1,1,1,1],[0,1,0,1]]\n",
        "pair 1 is not 4");
  fails("cameras: []\n", "no `cameras:` list");
  fails("something: 1\n", "no `cameras:` list");
  fails("cameras:\n  - name: a\n", "no `pairs:`");
  fails(
      "cameras: [ {name: a, pairs: [[0,0,0,0],[1,0,1,0],[1,1,1,1],[0,1,0,1]]},\n"
      "           {name: a, pairs: [[0,0,0,0],[1,0,1,0],[1,1,1,1],[0,1,0,1]]} ]\n",
      "listed twice");
  fails("cameras: [ {name: a, pairs: [[0,0,\n", "not YAML");
  EXPECT_FALSE(ReadCalibration("/nonexistent/calib.yaml", &cams, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

TEST(FixedCameraPlugin, GivesEachBlobItsFloorPosition) {
  cv::setRNGSeed(2);
  FixedCameraPlugin plugin(BlobConfig{}, "test");
  plugin.set_calibration(FloorHomography(cv::Matx33d(0.02, 0, 0, 0, 0.05, 0, 0, 0, 1)));
  std::vector<ImageBox> people;
  ImageResult r;
  std::string error;
  for (int k = 0; k < 30; ++k)
    ASSERT_TRUE(plugin.Process({0, Scene(k, &people, k < 20)}, &r, &error));
  ASSERT_EQ(r.detections.size(), 2u);
  for (const ImageDetection& d : r.detections) {
    ASSERT_TRUE(d.map.has_value());
    EXPECT_NEAR(d.map->x(), 0.02f * d.box.cx(), 1e-4);
    EXPECT_NEAR(d.map->y(), 0.05f * (d.box.y + d.box.height), 1e-4);
  }
  EXPECT_EQ(r.state, "watching");
}

// OpenCV's sample video (Debian opencv-doc): pedestrians from a fixed elevated camera. No ground
// truth, so: plausible and stable counts. Measured on all 795 frames: median 5 blobs (1–8),
// the count changing by 0.28 on average from one frame to the next.
TEST(FixedCameraVtest, BlobCountsArePlausibleAndStableFromFrameToFrame) {
  const std::string video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (!std::filesystem::exists(video))
    GTEST_SKIP() << video << " absent (Debian package opencv-doc; scripts/setup installs it)";
  cv::VideoCapture cap(video);
  ASSERT_TRUE(cap.isOpened());
  BlobDetector d(BlobConfig{});
  cv::Mat f;
  std::vector<int> counts;
  for (int k = 0; k < 300 && cap.read(f); ++k) counts.push_back(int(d.Apply(f).size()));
  ASSERT_EQ(counts.size(), 300u);
  int plausible = 0, jumps = 0;
  double change = 0;
  for (std::size_t i = 30; i < counts.size(); ++i) {
    plausible += counts[i] >= 1 && counts[i] <= 10;
    change += std::abs(counts[i] - counts[i - 1]);
    jumps += std::abs(counts[i] - counts[i - 1]) > 2;
  }
  std::printf("vtest frames 31-300: %d with 1-10 blobs, mean change %.2f, %d jumps > 2\n",
              plausible, change / 270, jumps);
  EXPECT_GE(plausible, 260);
  EXPECT_LT(change / 270, 0.6);
  EXPECT_LE(jumps, 3);
}

// The 8 MOT17-04 frames: OpenCV's HOG people detector against gt.txt. Measured P 0.699, R 0.381
// at full size. (The blobs find no one here: 8 frames, 0.27 s, are too few for any background
// model to learn the street without its standing and slow pedestrians.)
TEST(FixedCameraMot17, HogFindsAThirdOfThePedestriansMostlyRightly) {
  PPTRACK_REQUIRE_DATA(gt, "fixedcam/MOT17-04/gt/gt.txt");
  const std::string dir = gt.substr(0, gt.size() - std::string("/gt/gt.txt").size());
  std::map<int, std::vector<ImageBox>> truth;
  std::string error;
  ASSERT_TRUE(ReadMotChallengeBoxes(gt, &truth, &error)) << error;
  EXPECT_EQ(truth[1].size(), 42u) << "considered pedestrians of frame 1";
  HogPeopleDetector hog(1.0);
  DetectionScore s;
  for (int frame : {1, 8}) {  // two of the eight frames keep the test short
    char name[32];
    std::snprintf(name, sizeof(name), "/img1/%06d.jpg", frame);
    const cv::Mat img = cv::imread(dir + name);
    ASSERT_FALSE(img.empty()) << dir << name;
    s += ScoreDetections(truth[frame], hog.Detect(img));
  }
  std::printf("MOT17-04 frames 1, 8: HOG P %.3f R %.3f\n", s.precision(), s.recall());
  EXPECT_EQ(s.true_positives + s.false_negatives, 84);
  EXPECT_GE(s.precision(), 0.6);
  EXPECT_GE(s.recall(), 0.3);
}

// The same real frames at half size (960 × 540), where the pedestrians are 48–125 px tall,
// most of them shorter than HOG's 128-px window: OpenCV's pyramid, which only shrinks the
// frame, finds a sixth of those 60–128 px tall; enlarging it up to 2× finds more than twice as
// many, as rightly. Measured on all 8 frames (`fixedcam eval --hog-scale 0.5 [--hog-upscale 2]`):
// P 0.629 R 0.175 → P 0.731 R 0.391.
TEST(FixedCameraMot17, AnUpscaledPyramidFindsTwiceThePeopleShorterThanTheWindow) {
  PPTRACK_REQUIRE_DATA(gt, "fixedcam/MOT17-04/gt/gt.txt");
  const std::string dir = gt.substr(0, gt.size() - std::string("/gt/gt.txt").size());
  std::map<int, std::vector<ImageBox>> truth;
  std::string error;
  ASSERT_TRUE(ReadMotChallengeBoxes(gt, &truth, &error)) << error;
  const HogPeopleDetector opencv(0.5, 1.0), upscaled(0.5, 2.0);
  EXPECT_NEAR(upscaled.MinPersonHeight(), 2 * 0.8 * 128 / 2.0, 1e-9) << "in full-size pixels";
  DetectionScore plain, up, plain_all, up_all;
  for (int frame : {1, 8}) {
    char name[32];
    std::snprintf(name, sizeof(name), "/img1/%06d.jpg", frame);
    const cv::Mat img = cv::imread(dir + name);
    ASSERT_FALSE(img.empty()) << dir << name;
    // 60–128 px tall in the half-size frame HOG sees: 120–256 px in gt.txt's pixels.
    const std::vector<ImageBox> a = opencv.Detect(img), b = upscaled.Detect(img);
    plain += ScoreDetectionsByHeight(truth[frame], a, 120, 256);
    up += ScoreDetectionsByHeight(truth[frame], b, 120, 256);
    plain_all += ScoreDetections(truth[frame], a);
    up_all += ScoreDetections(truth[frame], b);
  }
  std::printf(
      "MOT17-04 frames 1, 8 at half size, people 60-128 px: P %.3f R %.3f -> P %.3f R %.3f\n",
      plain.precision(), plain.recall(), up.precision(), up.recall());
  EXPECT_GE(plain.true_positives + plain.false_negatives, 60) << "most people are in the band";
  EXPECT_GT(plain.true_positives, 0);
  EXPECT_GE(up.recall(), 2 * plain.recall());
  EXPECT_GE(up.precision(), 0.6);
  EXPECT_GE(up_all.true_positives, 2 * plain_all.true_positives) << "over all heights too";
}

// The height bands: a truth outside the band and the detection matched to it are ignored; an
// unmatched detection counts against the band it is in.
TEST(FixedCameraMot17, ScoresByHeightIgnoreTheOtherBand) {
  const std::vector<ImageBox> truth = {{0, 0, 40, 100}, {100, 0, 80, 200}, {300, 0, 30, 90}};
  const std::vector<ImageBox> found = {{2, 0, 40, 100},     // the short one
                                       {100, 2, 80, 200},   // the tall one
                                       {500, 0, 30, 80},    // nobody, short
                                       {700, 0, 60, 150}};  // nobody, tall
  const DetectionScore small = ScoreDetectionsByHeight(truth, found, 60, 128);
  EXPECT_EQ(small.true_positives, 1);
  EXPECT_EQ(small.false_negatives, 1);  // the one at x 300
  EXPECT_EQ(small.false_positives, 1);  // the one at x 500
  const DetectionScore tall = ScoreDetectionsByHeight(truth, found, 128, 1e9f);
  EXPECT_EQ(tall.true_positives, 1);
  EXPECT_EQ(tall.false_negatives, 0);
  EXPECT_EQ(tall.false_positives, 1);  // the one at x 700
  // On a distractor (a static person, a reflection) a detection is neither true nor false.
  const DetectionScore all = ScoreDetections(truth, found, 0.5, {{702, 0, 60, 150}});
  EXPECT_EQ(all.true_positives, 2);
  EXPECT_EQ(all.false_positives, 1);  // only the one at x 500
  EXPECT_EQ(ScoreDetections(truth, found).false_positives, 2);
}

// MOTChallenge's gt.txt: pedestrians (conf 1, class 1) are the truth; its distractor classes (2
// person on a vehicle, 7 static person, 8 distractor, 12 reflection) regions to ignore; cars,
// occluders and conf-0 pedestrians neither.
TEST(FixedCameraMot17, GroundTruthKeepsDistractorsApart) {
  const std::string path = ::testing::TempDir() + "/mot_gt.txt";
  std::ofstream(path) << "1,1,11,21,30,60,1,1,0.9\n"
                         "1,2,101,21,30,60,1,7,1\n"   // static person
                         "1,3,201,21,30,60,1,12,1\n"  // reflection
                         "1,4,301,21,80,40,0,3,1\n"   // car
                         "1,5,401,21,30,60,0,1,1\n"   // pedestrian not to consider
                         "2,1,12,21,30,60,1,1,0.9\n";
  std::map<int, std::vector<ImageBox>> truth, ignore;
  std::string error;
  ASSERT_TRUE(ReadMotChallengeBoxes(path, &truth, &error, &ignore)) << error;
  ASSERT_EQ(truth[1].size(), 1u);
  EXPECT_FLOAT_EQ(truth[1][0].x, 10);  // 1-based
  ASSERT_EQ(ignore[1].size(), 2u);
  EXPECT_FLOAT_EQ(ignore[1][0].x, 100);
  EXPECT_FLOAT_EQ(ignore[1][1].x, 200);
  EXPECT_EQ(truth[2].size(), 1u);
  EXPECT_TRUE(ignore[2].empty());
}

}  // namespace
}  // namespace pptrack
