#include "pipeline/image_plugin.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace pptrack {

cv::Mat BgrFromRgb(const RgbImage& img) {
  const cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

RgbImage RgbFromBgr(const cv::Mat& m) {
  RgbImage img;
  img.width = m.cols, img.height = m.rows;
  img.rgb.resize(std::size_t(m.cols) * m.rows * 3);
  cv::Mat rgb(m.rows, m.cols, CV_8UC3, img.rgb.data());
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);  // writes into img.rgb (same size and type)
  return img;
}
namespace {

// Twice the area of the triangle a, b, c, relative to the squared longest side: ~0 when the three
// are on a line.
double Flatness(const cv::Point2f& a, const cv::Point2f& b, const cv::Point2f& c) {
  const double cross = double(b.x - a.x) * (c.y - a.y) - double(b.y - a.y) * (c.x - a.x);
  const double l = std::max({cv::norm(b - a), cv::norm(c - a), cv::norm(c - b)});
  return l > 0 ? std::abs(cross) / (l * l) : 0.0;
}

bool AnyThreeCollinear(const std::vector<cv::Point2f>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      for (std::size_t k = j + 1; k < p.size(); ++k)
        if (Flatness(p[i], p[j], p[k]) < 1e-3) return true;
  return false;
}

bool AllCollinear(const std::vector<cv::Point2f>& p) {
  for (std::size_t k = 2; k < p.size(); ++k)
    if (Flatness(p[0], p[1], p[k]) >= 1e-3) return false;
  return true;
}

}  // namespace

bool FloorHomography::Fit(const std::vector<cv::Point2f>& image,
                          const std::vector<cv::Point2f>& map, FloorHomography* out,
                          std::string* error) {
  if (image.size() != map.size()) {
    *error = "homography: " + std::to_string(image.size()) + " image points but " +
             std::to_string(map.size()) + " map points";
    return false;
  }
  if (image.size() < 4) {
    *error = "homography: " + std::to_string(image.size()) + " point pairs; at least 4 are needed";
    return false;
  }
  for (std::size_t i = 0; i < image.size(); ++i)
    if (!std::isfinite(image[i].x) || !std::isfinite(image[i].y) || !std::isfinite(map[i].x) ||
        !std::isfinite(map[i].y)) {
      *error = "homography: pair " + std::to_string(i + 1) + " is not finite";
      return false;
    }
  // Four pairs determine H exactly only when no three are collinear; more pairs only need
  // not all to be on one line.
  if (image.size() == 4 ? (AnyThreeCollinear(image) || AnyThreeCollinear(map))
                        : (AllCollinear(image) || AllCollinear(map))) {
    *error =
        "homography: the points are (nearly) collinear, so the floor plane is not fixed "
        "(degenerate)";
    return false;
  }
  const cv::Mat h = cv::findHomography(image, map, 0);
  if (h.empty() || !cv::checkRange(h) || std::abs(cv::determinant(h)) < 1e-12) {
    *error = "homography: degenerate fit";
    return false;
  }
  out->h_ = cv::Matx33d(h);
  return true;
}

Eigen::Vector2f FloorHomography::ToMap(const cv::Point2f& p) const {
  const cv::Vec3d q = h_ * cv::Vec3d(p.x, p.y, 1);
  return {float(q[0] / q[2]), float(q[1] / q[2])};
}

bool ImagePlugin::Process(const ImageFrame& frame, ImageResult* result, std::string* error) {
  if (frame.image.empty() || frame.image.depth() != CV_8U ||
      (frame.image.channels() != 1 && frame.image.channels() != 3)) {
    *error = name() + ": the frame is empty or not 8-bit grey / BGR";
    return false;
  }
  *result = ImageResult{};
  result->stamp = frame.stamp;
  if (!DoProcess(frame, result, error)) return false;
  if (calibration_) {
    for (ImageDetection& d : result->detections) d.map = calibration_->ContactPoint(d.box);
    for (ImageTrack& t : result->tracks) t.map = calibration_->ContactPoint(t.box);
  }
  return true;
}

}  // namespace pptrack
