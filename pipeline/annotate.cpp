// The one translation unit of pipeline/ that includes OpenCV (drawing and image writing).
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/output.hpp"

namespace pptrack {

bool WriteAnnotatedImage(const std::string& path, const Frame& frame, const DetectionResult& r,
                         std::string* error) {
  cv::Mat bgr;
  if (frame.image.empty()) {
    bgr = cv::Mat(frame.intrinsics.height, frame.intrinsics.width, CV_8UC3, cv::Scalar::all(0));
  } else {
    const cv::Mat rgb(frame.image.height, frame.image.width, CV_8UC3,
                      const_cast<std::uint8_t*>(frame.image.rgb.data()));
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  }
  auto draw = [&](const PersonCandidate& p, const cv::Scalar& color) {
    const cv::Rect box(int(std::lround(p.box.x)), int(std::lround(p.box.y)),
                       int(std::lround(p.box.width)), int(std::lround(p.box.height)));
    cv::rectangle(bgr, box, color, 2);
    char label[64];
    if (std::isfinite(p.confidence))
      std::snprintf(label, sizeof(label), "%.2f", p.confidence);
    else
      std::snprintf(label, sizeof(label), "%.2fm", p.height_m);
    cv::putText(bgr, label, cv::Point(box.x, std::max(12, box.y - 4)), cv::FONT_HERSHEY_SIMPLEX,
                0.5, color, 1, cv::LINE_AA);
  };
  for (const auto& p : r.rejected) draw(p, cv::Scalar(0, 0, 255));
  for (const auto& p : r.people) draw(p, cv::Scalar(0, 220, 0));
  try {
    if (!cv::imwrite(path, bgr)) {
      *error = path + ": cannot write image";
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = path + ": cannot write image (" + e.msg + ")";
    return false;
  }
  return true;
}

}  // namespace pptrack
