#include "people/dalal_triggs_hog.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <random>
#include <stdexcept>

#include "people/area_resize.hpp"
#include "people/hog_classifier.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

// OpenCV's scores of every window at an 8 px stride, and pptrack's, side by side.
struct Comparison {
  std::size_t opencv_windows = 0, pptrack_windows = 0;
  double max_difference = 0.0;
};

Comparison CompareWindows(const cv::Mat& image) {
  static const std::vector<float> svm = cv::HOGDescriptor::getDefaultPeopleDetector();
  cv::HOGDescriptor opencv;
  opencv.setSVMDetector(svm);
  const DalalTriggsHog ours(svm);
  std::vector<cv::Point> hits;
  std::vector<double> theirs;
  opencv.detect(image, hits, theirs, -1e9, cv::Size(8, 8));
  DalalTriggsHog::Workspace ws;
  std::vector<float> scores;
  int windows_x = 0;
  ours.ScoreWindows(image.data, image.cols, image.rows, image.step, &ws, &scores, &windows_x);
  Comparison c;
  c.opencv_windows = theirs.size();
  c.pptrack_windows = scores.size();
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    const std::size_t mine = std::size_t(hits[i].y / 8) * windows_x + hits[i].x / 8;
    if (mine >= scores.size()) return c;
    c.max_difference = std::max(c.max_difference, std::abs(double(scores[mine]) - theirs[i]));
  }
  return c;
}

// The bar: OpenCV's scores within 1e-3, on the same windows. They agree to float
// rounding (~1e-6); the bound leaves room for another compiler's rounding, not for another method.
TEST(DalalTriggsHog, SameWindowScoresAsOpenCvOnARealFrame) {
  PPTRACK_REQUIRE_DATA(frame_path, "fixedcam/MOT17-04/img1/000001.jpg");
  const cv::Mat frame = cv::imread(frame_path);
  ASSERT_FALSE(frame.empty());
  // Crops of people and background at sizes that are and are not multiples of the 8 px grid, one
  // exactly a window. Copies: of a view into a larger image OpenCV's gradient reads the pixels
  // beyond the view's edge, DalalTriggsHog reflects at the edge of what it is given.
  const std::vector<cv::Rect> crops{{900, 400, 64, 128},   {300, 200, 104, 204},
                                    {1200, 500, 89, 179},  {0, 0, 131, 257},
                                    {1790, 950, 130, 130}, {600, 300, 250, 300}};
  std::size_t windows = 0;
  for (const cv::Rect& r : crops) {
    const Comparison c = CompareWindows(frame(r).clone());
    EXPECT_EQ(c.pptrack_windows, c.opencv_windows) << r;
    EXPECT_LT(c.max_difference, 1e-3) << r;
    windows += c.opencv_windows;
  }
  EXPECT_EQ(windows, 1u + 6u * 10u + 4u * 7u + 9u * 17u + 9u * 1u + 24u * 22u);
  // The whole frame at half size: 113 × 52 windows, people and background alike.
  cv::Mat half;
  cv::resize(frame, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  const Comparison c = CompareWindows(half);
  EXPECT_EQ(c.pptrack_windows, c.opencv_windows);
  EXPECT_EQ(c.opencv_windows, 113u * 52u);
  EXPECT_LT(c.max_difference, 1e-3);
}

// The blocks themselves, against OpenCV's descriptor of the window at (8, 16).
TEST(DalalTriggsHog, BlocksAreOpenCvsDescriptor) {
  PPTRACK_REQUIRE_DATA(frame_path, "fixedcam/MOT17-04/img1/000001.jpg");
  const cv::Mat crop = cv::imread(frame_path)(cv::Rect(300, 200, 104, 204)).clone();
  cv::HOGDescriptor opencv;
  std::vector<float> descriptor;
  opencv.compute(crop, descriptor, cv::Size(8, 8), cv::Size(0, 0), {cv::Point(8, 16)});
  ASSERT_EQ(descriptor.size(), std::size_t(DalalTriggsHog::kDescriptorSize));
  const DalalTriggsHog ours(cv::HOGDescriptor::getDefaultPeopleDetector());
  DalalTriggsHog::Workspace ws;
  ours.ComputeBlocks(crop.data, crop.cols, crop.rows, crop.step, &ws);
  ASSERT_EQ(ws.blocks_x, 12);
  ASSERT_EQ(ws.blocks_y, 24);
  double max_difference = 0.0;
  for (int bx = 0; bx < DalalTriggsHog::kWindowBlocksX; ++bx)
    for (int by = 0; by < DalalTriggsHog::kWindowBlocksY; ++by)
      for (int k = 0; k < DalalTriggsHog::kBlockValues; ++k) {
        const float theirs = descriptor[(bx * DalalTriggsHog::kWindowBlocksY + by) * 36 + k];
        const float mine = ws.blocks[((bx + 1) * ws.blocks_y + by + 2) * 36 + k];
        max_difference = std::max(max_difference, double(std::abs(theirs - mine)));
      }
  EXPECT_LT(max_difference, 1e-5);
}

// Images made to hit the corner cases: flat colour (no gradient at all), noise, and two channels
// whose gradients are equally strong in different directions (OpenCV keeps the lower channel).
TEST(DalalTriggsHog, SameScoresAsOpenCvOnMadeImages) {
  std::mt19937 rng(7);
  for (const cv::Size size : {cv::Size(64, 128), cv::Size(65, 131), cv::Size(71, 137)}) {
    cv::Mat flat(size, CV_8UC3, cv::Scalar(90, 120, 30));
    cv::Mat noise(size, CV_8UC3);
    cv::randu(noise, 0, 256);
    cv::Mat ties(size, CV_8UC3);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        ties.at<cv::Vec3b>(y, x) = cv::Vec3b((x * 7) % 256, (y * 7) % 256, 100);
    for (const cv::Mat& image : {flat, noise, ties}) {
      const Comparison c = CompareWindows(image);
      EXPECT_EQ(c.pptrack_windows, c.opencv_windows) << size;
      EXPECT_GE(c.opencv_windows, 1u);
      EXPECT_LT(c.max_difference, 1e-3) << size;
    }
  }
}

TEST(DalalTriggsHog, ImagesSmallerThanAWindowHaveNoScores) {
  const DalalTriggsHog ours(cv::HOGDescriptor::getDefaultPeopleDetector());
  DalalTriggsHog::Workspace ws;
  std::vector<float> scores{1.0f};
  const cv::Mat small(127, 200, CV_8UC3, cv::Scalar::all(50));
  ours.ScoreWindows(small.data, small.cols, small.rows, small.step, &ws, &scores);
  EXPECT_TRUE(scores.empty());
  ours.ComputeBlocks(small.data, 15, 15, small.step, &ws);
  EXPECT_EQ(ws.blocks_x, 0);
  EXPECT_TRUE(ws.blocks.empty());
}

TEST(DalalTriggsHog, AnSvmOfAnotherSizeIsRefused) {
  EXPECT_THROW(DalalTriggsHog(std::vector<float>(100, 0.0f)), std::invalid_argument);
  EXPECT_NO_THROW(DalalTriggsHog(std::vector<float>(3780, 0.0f)));  // no bias
}

// The classifier the pipeline runs: the same search of the candidate's box, the same scores as
// with OpenCV's HOGDescriptor — inside the frame, across its borders, at every window scale.
TEST(PptrackHogClassifier, SameScoresAsOpenCvsClassifierOnFivePeople) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  Frame f;
  std::string error;
  ASSERT_TRUE(LoadPcdFrame(pcd, CameraIntrinsics{}, &f, &error)) << error;
  for (int stride : {8, 16}) {
    HogConfig cfg;
    cfg.stride_px = stride;
    cfg.kind = HogClassifierKind::kPptrack;
    const auto ours = HogClassifier::Create(cfg, &error);
    ASSERT_TRUE(ours) << error;
    cfg.kind = HogClassifierKind::kOpenCv;
    const auto theirs = HogClassifier::Create(cfg, &error);
    ASSERT_TRUE(theirs) << error;
    std::vector<PersonCandidate> people;
    for (float cx : {-30.5f, 120.0f, 240.0f, 319.5f, 455.25f, 630.0f})
      for (float h : {70.0f, 180.0f, 260.0f, 400.0f}) {
        PersonCandidate p;
        p.center_px = {cx, 230.7f};
        p.top_px = {cx, 230.7f - h / 2};
        p.bottom_px = {cx, 230.7f + h / 2};
        people.push_back(p);
      }
    const std::vector<double> a = ours->ScoreAll(f.image, people);
    const std::vector<double> b = theirs->ScoreAll(f.image, people);
    ASSERT_EQ(a.size(), people.size());
    int above = 0;
    for (std::size_t i = 0; i < people.size(); ++i) {
      ASSERT_TRUE(std::isfinite(a[i]) && std::isfinite(b[i])) << i;
      EXPECT_NEAR(a[i], b[i], 1e-3) << "stride " << stride << ", candidate " << i;
      above += b[i] > DefaultHogBounds(HogClassifierKind::kOpenCv).min_confidence;
    }
    EXPECT_GT(above, 0);  // people among the boxes, not only background
  }
}

TEST(PptrackHogClassifier, StrideOffTheBlockGridIsANamedError) {
  HogConfig c;
  c.stride_px = 12;
  std::string error;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("multiple of 8"), std::string::npos) << error;
  c.kind = HogClassifierKind::kOpenCv;
  EXPECT_TRUE(c.IsValid(&error)) << error;
}

// ---- The area resizing of search regions (people/area_resize.hpp) against cv::resize ----

// Bytes of `ours` that differ from cv::resize(src, size, INTER_AREA); -1 when ours refused.
int AreaResizeDifferences(const cv::Mat& src, cv::Size size, AreaResizer* resizer) {
  cv::Mat theirs, ours(size, CV_8UC3, cv::Scalar::all(7));
  cv::resize(src, theirs, size, 0, 0, cv::INTER_AREA);
  if (!resizer->Resize(src.data, src.cols, src.rows, src.step, ours.data, size.width, size.height,
                       ours.step))
    return -1;
  cv::Mat diff;
  cv::compare(ours.reshape(1), theirs.reshape(1), diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}

// Noise, gradients and flat areas at factors from 1 to 3.5 on each axis (one of them 1 or 2 on
// its own), odd sizes, views with a row step of their own: every byte OpenCV's.
TEST(AreaResizer, EveryPixelIsOpenCvsOnMadeImages) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), size(17, 260);
  AreaResizer resizer;
  int cases = 0;
  for (int n = 0; n < 160; ++n) {
    const int w = size(rng), h = size(rng);
    cv::Mat big(h + 6, w + 9, CV_8UC3);
    for (int y = 0; y < big.rows; ++y)
      for (int x = 0; x < big.cols; ++x) {
        auto* p = big.ptr<cv::Vec3b>(y) + x;
        for (int c = 0; c < 3; ++c)
          (*p)[c] = n % 3 == 0   ? std::uint8_t(byte(rng))
                    : n % 3 == 1 ? std::uint8_t((x * (c + 1) + y * 3) % 256)
                                 : std::uint8_t(x < w / 2 ? 40 : 210);
      }
    const cv::Mat src = big(cv::Rect(4, 3, w, h));  // a view: its step is not 3 · w
    const double fx = 1.0 + (n % 10) * 0.25, fy = n % 7 == 0 ? 1.0 : 1.0 + (n % 13) * 0.19;
    const cv::Size to(std::max(1, int(w / fx)), std::max(1, int(h / fy)));
    if (!AreaResizer::Handles(w, h, to.width, to.height)) continue;
    EXPECT_EQ(AreaResizeDifferences(src, to, &resizer), 0)
        << w << "x" << h << " -> " << to.width << "x" << to.height;
    ++cases;
  }
  EXPECT_GT(cases, 140);
}

// The regions the classifier scales on a real frame (five_people.pcd): each person-sized box at
// the sizes a candidate's three scales ask for.
TEST(AreaResizer, EveryPixelIsOpenCvsOnARealFrame) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  Frame f;
  std::string error;
  ASSERT_TRUE(LoadPcdFrame(pcd, CameraIntrinsics{}, &f, &error)) << error;
  const cv::Mat frame(f.image.height, f.image.width, CV_8UC3, f.image.rgb.data());
  AreaResizer resizer;
  int cases = 0;
  for (const cv::Rect r : {cv::Rect(200, 120, 140, 200), cv::Rect(10, 40, 250, 430),
                           cv::Rect(400, 100, 121, 243), cv::Rect(300, 0, 333, 479)})
    for (double f_scale : {0.51, 0.64, 0.75, 0.87, 0.99}) {
      const cv::Size to(std::max(64, int(std::lround(r.width * f_scale))),
                        std::max(128, int(std::lround(r.height * f_scale))));
      if (!AreaResizer::Handles(r.width, r.height, to.width, to.height)) continue;
      EXPECT_EQ(AreaResizeDifferences(frame(r), to, &resizer), 0) << r << " -> " << to;
      ++cases;
    }
  EXPECT_GE(cases, 17);
}

// The region cut with its border replicated, as the classifier did before ResizeRegion.
cv::Mat CutReplicated(const cv::Mat& img, const cv::Rect& r) {
  const cv::Rect inside = r & cv::Rect(0, 0, img.cols, img.rows);
  cv::Mat out;
  cv::copyMakeBorder(img(inside), out, inside.y - r.y, r.y + r.height - inside.y - inside.height,
                     inside.x - r.x, r.x + r.width - inside.x - inside.width, cv::BORDER_REPLICATE);
  return out;
}

// Regions past each edge and corner of a real frame (five_people.pcd, up to twice its height) and
// of noise (up to five times; a near person's region at the pyramid's coarsest level is), and
// regions inside them: every byte what cv::resize gives of the region cut with its border
// replicated.
TEST(AreaResizer, ARegionPastTheImagesEdgeIsOpenCvsOfItsReplicatedBorder) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  Frame f;
  std::string error;
  ASSERT_TRUE(LoadPcdFrame(pcd, CameraIntrinsics{}, &f, &error)) << error;
  const cv::Mat frame(f.image.height, f.image.width, CV_8UC3, f.image.rgb.data());
  cv::Mat noise(97, 61, CV_8UC3);
  cv::randu(noise, 0, 256);
  std::mt19937 rng(5);
  AreaResizer resizer;
  int cases = 0, past_edge = 0;
  for (const cv::Mat& img : {frame, noise}) {
    const int most = img.cols > 100 ? 2 * img.rows : 5 * img.rows;
    std::uniform_int_distribution<int> x0(-most / 2, img.cols - 1), y0(-most / 2, img.rows - 1);
    std::uniform_int_distribution<int> side(2, most);
    for (int n = 0; n < 100; ++n) {
      cv::Rect r(x0(rng), y0(rng), side(rng), side(rng));
      if ((r & cv::Rect(0, 0, img.cols, img.rows)).area() == 0) continue;
      const double f_scale = 0.15 + 0.84 * (n % 11) / 10.0;
      const cv::Size to(std::max(1, int(r.width * f_scale)), std::max(1, int(r.height * f_scale)));
      if (!AreaResizer::Handles(r.width, r.height, to.width, to.height)) continue;
      cv::Mat theirs, ours(to, CV_8UC3, cv::Scalar::all(7)), diff;
      cv::resize(CutReplicated(img, r), theirs, to, 0, 0, cv::INTER_AREA);
      ASSERT_TRUE(resizer.ResizeRegion(img.data, img.cols, img.rows, img.step, r.x, r.y, r.width,
                                       r.height, ours.data, to.width, to.height, ours.step));
      cv::compare(ours.reshape(1), theirs.reshape(1), diff, cv::CMP_NE);
      EXPECT_EQ(cv::countNonZero(diff), 0) << r << " -> " << to;
      ++cases;
      past_edge += (r & cv::Rect(0, 0, img.cols, img.rows)) != r;
    }
  }
  EXPECT_GT(cases, 120);
  EXPECT_GT(past_edge, 90);
  // A region wholly outside the image is refused, and nothing is written.
  cv::Mat dst(20, 20, CV_8UC3, cv::Scalar::all(1));
  EXPECT_FALSE(resizer.ResizeRegion(noise.data, noise.cols, noise.rows, noise.step, noise.cols, 0,
                                    30, 30, dst.data, 20, 20, dst.step));
  EXPECT_FALSE(resizer.ResizeRegion(noise.data, noise.cols, noise.rows, noise.step, -30, -30, 30,
                                    30, dst.data, 20, 20, dst.step));
  EXPECT_EQ(cv::countNonZero(dst.reshape(1) != 1), 0);
}

// Growing on either axis, whole factors on both (OpenCV's other paths) and empty sizes are
// refused, and nothing is written.
TEST(AreaResizer, RefusesWhatOpenCvDoesAnotherWay) {
  EXPECT_FALSE(AreaResizer::Handles(100, 100, 101, 50));
  EXPECT_FALSE(AreaResizer::Handles(100, 100, 50, 50));
  EXPECT_FALSE(AreaResizer::Handles(100, 100, 100, 100));
  EXPECT_FALSE(AreaResizer::Handles(0, 100, 0, 50));
  EXPECT_TRUE(AreaResizer::Handles(100, 100, 100, 60));
  EXPECT_TRUE(AreaResizer::Handles(100, 100, 50, 49));
  const cv::Mat src(100, 100, CV_8UC3, cv::Scalar::all(9));
  cv::Mat dst(50, 50, CV_8UC3, cv::Scalar::all(1));
  AreaResizer resizer;
  EXPECT_FALSE(resizer.Resize(src.data, 100, 100, src.step, dst.data, 50, 50, dst.step));
  EXPECT_EQ(cv::countNonZero(dst.reshape(1) != 1), 0);
}

}  // namespace
}  // namespace pptrack
