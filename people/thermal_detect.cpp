#include "people/thermal_detect.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <sstream>

#include "filters/validate.hpp"

namespace pptrack {

bool WarmRegionConfig::IsValid(std::string* error) const {
  if (!(sigmas > -5 && sigmas < 10)) return Violation(error, "-5 < warm sigmas < 10");
  if (open_px < 0 || open_px > 50 || close_px < 0 || close_px > 50)
    return Violation(error, "0 <= warm open_px, close_px <= 50");
  if (!(min_height > 0 && min_height < max_height && max_height <= 1))
    return Violation(error, "0 < warm min_height < max_height <= 1");
  if (!(min_aspect > 0 && min_aspect < max_aspect))
    return Violation(error, "0 < min_aspect < max_aspect");
  if (!(min_fill >= 0 && min_fill <= 1)) return Violation(error, "0 <= warm min_fill <= 1");
  return true;
}

std::vector<ImageBox> DetectWarmRegions(const cv::Mat& grey, const WarmRegionConfig& c) {
  CV_Assert(grey.type() == CV_8UC1);
  std::vector<ImageBox> out;
  if (grey.empty()) return out;
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  cv::Mat warm;
  cv::threshold(grey, warm, mean[0] + c.sigmas * sd[0], 255, cv::THRESH_BINARY);
  if (c.open_px > 0)
    cv::morphologyEx(warm, warm, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {c.open_px, c.open_px}));
  if (c.close_px > 0)  // taller than wide: bridges a belt or a cool jacket between head and legs
    cv::morphologyEx(warm, warm, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {c.close_px, 2 * c.close_px}));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(warm, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    const float aspect = float(h) / float(w), rel = float(h) / float(grey.rows);
    if (rel < c.min_height || rel > c.max_height) continue;
    if (aspect < c.min_aspect || aspect > c.max_aspect) continue;
    if (area < c.min_fill * float(w) * float(h)) continue;
    out.push_back({float(stats.at<int>(i, cv::CC_STAT_LEFT)),
                   float(stats.at<int>(i, cv::CC_STAT_TOP)), float(w), float(h)});
  }
  std::sort(out.begin(), out.end(), [](const ImageBox& a, const ImageBox& b) {
    return a.width * a.height > b.width * b.height;
  });
  return out;
}

struct CascadePeopleDetector::Impl {
  cv::CascadeClassifier cascade;
};

CascadePeopleDetector::CascadePeopleDetector() : impl_(new Impl) {}
CascadePeopleDetector::~CascadePeopleDetector() = default;

std::unique_ptr<CascadePeopleDetector> CascadePeopleDetector::Load(const std::string& xml,
                                                                   std::string* error) {
  std::unique_ptr<CascadePeopleDetector> d(new CascadePeopleDetector);
  struct stat st;
  if (xml.empty() || ::stat(xml.c_str(), &st) != 0) {
    *error = "cascade file " + (xml.empty() ? std::string("(none)") : xml) +
             " not found (Debian: apt-get install opencv-data, or --cascade FILE)";
    return nullptr;
  }
  bool ok = false;
  try {
    ok = d->impl_->cascade.load(xml);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || d->impl_->cascade.empty()) {
    *error = xml + " is not a cascade classifier OpenCV can load";
    return nullptr;
  }
  return d;
}

std::vector<ImageBox> CascadePeopleDetector::Detect(const cv::Mat& grey) const {
  CV_Assert(grey.type() == CV_8UC1);
  const double s = grey.cols > max_width ? double(max_width) / grey.cols : 1.0;
  cv::Mat small;
  if (s < 1)
    cv::resize(grey, small, cv::Size(), s, s, cv::INTER_AREA);
  else
    small = grey;
  cv::Mat eq;
  cv::equalizeHist(small, eq);  // as OpenCV's samples do before detectMultiScale
  std::vector<cv::Rect> found;
  impl_->cascade.detectMultiScale(eq, found, scale_step, min_neighbours, 0, cv::Size(14, 28));
  std::vector<ImageBox> out;
  for (const cv::Rect& r : found)
    out.push_back({float(r.x / s), float(r.y / s), float(r.width / s), float(r.height / s)});
  return out;
}

std::string DefaultFullBodyCascade() {
  for (const char* p : {"/usr/share/opencv4/haarcascades/haarcascade_fullbody.xml",
                        "/usr/share/opencv/haarcascades/haarcascade_fullbody.xml"}) {
    struct stat st;
    if (::stat(p, &st) == 0) return p;
  }
  return "";
}

double IntersectionOverUnion(const ImageBox& a, const ImageBox& b) {
  const float ix = std::max(0.0f, std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x));
  const float iy = std::max(0.0f, std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y));
  const double inter = double(ix) * iy;
  const double uni = double(a.width) * a.height + double(b.width) * b.height - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double DetectionScore::precision() const {
  const int d = true_positives + false_positives;
  return d ? double(true_positives) / d : 1.0;
}
double DetectionScore::recall() const {
  const int t = true_positives + false_negatives;
  return t ? double(true_positives) / t : 1.0;
}
DetectionScore& DetectionScore::operator+=(const DetectionScore& o) {
  true_positives += o.true_positives;
  false_positives += o.false_positives;
  false_negatives += o.false_negatives;
  return *this;
}

namespace {

// Greedy one-to-one matching, the best IoU first: the detection matched to each truth (-1: none).
std::vector<int> MatchDetections(const std::vector<ImageBox>& truth,
                                 const std::vector<ImageBox>& detected, double min_iou) {
  struct Pair {
    double iou;
    std::size_t t, d;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (std::size_t d = 0; d < detected.size(); ++d) {
      const double iou = IntersectionOverUnion(truth[t], detected[d]);
      if (iou >= min_iou) pairs.push_back({iou, t, d});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  std::vector<int> match(truth.size(), -1);
  std::vector<bool> d_used(detected.size());
  for (const Pair& p : pairs) {
    if (match[p.t] >= 0 || d_used[p.d]) continue;
    match[p.t] = int(p.d);
    d_used[p.d] = true;
  }
  return match;
}

bool InIgnored(const ImageBox& d, const std::vector<ImageBox>& ignore, double min_iou) {
  return std::any_of(ignore.begin(), ignore.end(),
                     [&](const ImageBox& g) { return IntersectionOverUnion(d, g) >= min_iou; });
}

}  // namespace

DetectionScore ScoreDetections(const std::vector<ImageBox>& truth,
                               const std::vector<ImageBox>& detected, double min_iou,
                               const std::vector<ImageBox>& ignore) {
  return ScoreDetectionsByHeight(truth, detected, -1, INFINITY, min_iou, ignore);
}

DetectionScore ScoreDetectionsByHeight(const std::vector<ImageBox>& truth,
                                       const std::vector<ImageBox>& detected, float min_height,
                                       float max_height, double min_iou,
                                       const std::vector<ImageBox>& ignore) {
  const std::vector<int> match = MatchDetections(truth, detected, min_iou);
  auto in_band = [&](const ImageBox& b) { return b.height >= min_height && b.height < max_height; };
  std::vector<bool> d_used(detected.size());
  DetectionScore s;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (match[t] >= 0) d_used[std::size_t(match[t])] = true;
    if (!in_band(truth[t])) continue;
    ++(match[t] >= 0 ? s.true_positives : s.false_negatives);
  }
  for (std::size_t d = 0; d < detected.size(); ++d)
    if (!d_used[d] && in_band(detected[d]) && !InIgnored(detected[d], ignore, min_iou))
      ++s.false_positives;
  return s;
}

namespace {

// The text between <tag> and </tag> from `from` on; npos when there is none.
bool Element(const std::string& text, const std::string& tag, std::size_t from, std::size_t end,
             std::string* value, std::size_t* after) {
  const std::size_t a = text.find("<" + tag + ">", from);
  if (a == std::string::npos || a >= end) return false;
  const std::size_t b = text.find("</" + tag + ">", a);
  if (b == std::string::npos || b > end) return false;
  *value = text.substr(a + tag.size() + 2, b - a - tag.size() - 2);
  *after = b + tag.size() + 3;
  return true;
}

}  // namespace

bool ReadVocBoxes(const std::string& path, const std::string& label, std::vector<ImageBox>* boxes,
                  std::string* error) {
  boxes->clear();
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot read";
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find("<annotation") == std::string::npos) {
    *error = path + ": not a Pascal VOC annotation (no <annotation>)";
    return false;
  }
  std::size_t pos = 0;
  for (int object = 1;; ++object) {
    const std::size_t a = text.find("<object>", pos);
    if (a == std::string::npos) break;
    const std::size_t b = text.find("</object>", a);
    if (b == std::string::npos) {
      *error = path + ": object " + std::to_string(object) + " is not closed";
      return false;
    }
    pos = b + 9;
    std::string name, value;
    std::size_t after = 0;
    if (!Element(text, "name", a, b, &name, &after)) {
      *error = path + ": object " + std::to_string(object) + " has no <name>";
      return false;
    }
    if (name != label) continue;
    double v[4];
    const char* fields[4] = {"xmin", "ymin", "xmax", "ymax"};
    for (int k = 0; k < 4; ++k) {
      char* endp = nullptr;
      if (!Element(text, fields[k], a, b, &value, &after) ||
          (v[k] = std::strtod(value.c_str(), &endp), endp == value.c_str())) {
        *error =
            path + ": object " + std::to_string(object) + " has no numeric <" + fields[k] + ">";
        return false;
      }
    }
    if (!(v[2] > v[0] && v[3] > v[1])) {
      *error = path + ": object " + std::to_string(object) + " has xmax <= xmin or ymax <= ymin";
      return false;
    }
    boxes->push_back({float(v[0]), float(v[1]), float(v[2] - v[0]), float(v[3] - v[1])});
  }
  return true;
}

}  // namespace pptrack
