#include "people/fixed_camera_detect.hpp"

#include <algorithm>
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

HogPeopleDetector::HogPeopleDetector(double scale)
    : scale_(scale), hog_(std::make_unique<cv::HOGDescriptor>()) {
  hog_->setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
}

HogPeopleDetector::~HogPeopleDetector() = default;

std::vector<ImageBox> HogPeopleDetector::Detect(const cv::Mat& frame) const {
  cv::Mat small;
  if (scale_ != 1.0)
    cv::resize(frame, small, cv::Size(), scale_, scale_, cv::INTER_AREA);
  else
    small = frame;
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  hog_->detectMultiScale(small, found, weights, 0, cv::Size(8, 8), cv::Size(), 1.05, 2.0);
  std::vector<ImageBox> out;
  // The 64 × 128 window has a margin around the person; OpenCV's peopledetect sample tightens
  // each box to its middle 80 % across and 80 % down from 7 % below its top: so here.
  for (const cv::Rect& r : found)
    out.push_back({float((r.x + 0.1 * r.width) / scale_), float((r.y + 0.07 * r.height) / scale_),
                   float(0.8 * r.width / scale_), float(0.8 * r.height / scale_)});
  return out;
}

}  // namespace pptrack
