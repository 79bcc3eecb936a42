#include "people/fixed_camera_detect.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/video/background_segm.hpp>

#include "filters/validate.hpp"

namespace pptrack {

bool BlobConfig::IsValid(std::string* error) const {
  if (history < 1) return Violation(error, "blob history >= 1");
  if (!(var_threshold > 0)) return Violation(error, "blob var_threshold > 0");
  if (!(learning_rate == -1 || (learning_rate >= 0 && learning_rate <= 1)))
    return Violation(error, "blob learning_rate -1 or in [0, 1]");
  if (open_px < 0 || open_px > 50 || close_px < 0 || close_px > 50)
    return Violation(error, "0 <= blob open_px, close_px <= 50");
  if (!(min_area > 0 && min_area < max_area && max_area <= 1))
    return Violation(error, "0 < blob min_area < max_area <= 1");
  if (!(min_aspect > 0 && min_aspect < max_aspect))
    return Violation(error, "0 < blob min_aspect < max_aspect");
  return true;
}

BlobDetector::BlobDetector(const BlobConfig& config)
    : config_(config),
      mog2_(cv::createBackgroundSubtractorMOG2(config.history, config.var_threshold, true)) {}

BlobDetector::~BlobDetector() = default;

std::vector<ImageBox> BlobDetector::Apply(const cv::Mat& frame) {
  cv::Mat fg;
  mog2_->apply(frame, fg, config_.learning_rate);
  // MOG2 marks shadows 127 and foreground 255: keep the foreground only (§2.1: shadows removed).
  cv::threshold(fg, fg, 200, 255, cv::THRESH_BINARY);
  if (config_.open_px > 0)
    cv::morphologyEx(
        fg, fg, cv::MORPH_OPEN,
        cv::getStructuringElement(cv::MORPH_ELLIPSE, {config_.open_px, config_.open_px}));
  if (config_.close_px > 0)
    cv::morphologyEx(
        fg, fg, cv::MORPH_CLOSE,
        cv::getStructuringElement(cv::MORPH_ELLIPSE, {config_.close_px, 2 * config_.close_px}));
  foreground_ = fg;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 8, CV_32S);
  const double area = double(frame.rows) * frame.cols;
  std::vector<ImageBox> out;
  for (int i = 1; i < n; ++i) {
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const double a = stats.at<int>(i, cv::CC_STAT_AREA);
    const float aspect = float(h) / float(w);
    if (a < config_.min_area * area || a > config_.max_area * area) continue;
    if (aspect < config_.min_aspect || aspect > config_.max_aspect) continue;
    out.push_back({float(stats.at<int>(i, cv::CC_STAT_LEFT)),
                   float(stats.at<int>(i, cv::CC_STAT_TOP)), float(w), float(h)});
  }
  std::sort(out.begin(), out.end(), [](const ImageBox& a, const ImageBox& b) {
    return a.width * a.height > b.width * b.height;
  });
  return out;
}

namespace {

constexpr double kHogLevelStep = 1.05;  // detectMultiScale's scale0 here
constexpr int kHogGroupHits = 2;        // its finalThreshold
// OpenCV's peopledetect sample tightens each 64 × 128 window to its middle 80 % across and 80 %
// down from 7 % below its top: the person inside the window's margin.
constexpr double kTightX = 0.1, kTightY = 0.07, kTightSize = 0.8;

}  // namespace

HogPeopleDetector::HogPeopleDetector(double scale, double upscale)
    : scale_(scale), upscale_(std::max(1.0, upscale)), hog_(std::make_unique<cv::HOGDescriptor>()) {
  hog_->setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  if (upscale_ > 1.0) {
    hog_up_ = std::make_unique<cv::HOGDescriptor>();
    hog_up_->setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
    hog_up_->nlevels = int(std::ceil(std::log(upscale_) / std::log(kHogLevelStep)));
  }
}

HogPeopleDetector::~HogPeopleDetector() = default;

double HogPeopleDetector::MinPersonHeight() const {
  return kTightSize * hog_->winSize.height / upscale_ / scale_;
}

std::vector<ImageBox> HogPeopleDetector::Detect(const cv::Mat& frame) const {
  cv::Mat small;
  if (scale_ != 1.0)
    cv::resize(frame, small, cv::Size(), scale_, scale_, cv::INTER_AREA);
  else
    small = frame;
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  // Ungrouped hits (group threshold 0), grouped below with the upscaled pyramid's.
  hog_->detectMultiScale(small, found, weights, 0, cv::Size(8, 8), cv::Size(), kHogLevelStep, 0);
  if (hog_up_) {
    cv::Mat big;
    cv::resize(small, big, cv::Size(), upscale_, upscale_, cv::INTER_LINEAR);
    std::vector<cv::Rect> up;
    std::vector<double> up_weights;
    hog_up_->detectMultiScale(big, up, up_weights, 0, cv::Size(8, 8), cv::Size(), kHogLevelStep, 0);
    for (std::size_t i = 0; i < up.size(); ++i) {
      found.emplace_back(cvRound(up[i].x / upscale_), cvRound(up[i].y / upscale_),
                         cvRound(up[i].width / upscale_), cvRound(up[i].height / upscale_));
      weights.push_back(up_weights[i]);
    }
  }
  hog_->groupRectangles(found, weights, kHogGroupHits, 0.2);
  std::vector<ImageBox> out;
  for (const cv::Rect& r : found)
    out.push_back({float((r.x + kTightX * r.width) / scale_),
                   float((r.y + kTightY * r.height) / scale_), float(kTightSize * r.width / scale_),
                   float(kTightSize * r.height / scale_)});
  return out;
}

}  // namespace pptrack
