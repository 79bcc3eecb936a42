#include "people/pose.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

namespace pptrack {
namespace {
constexpr double kMinContrast = 16;  // grey levels between the region's coolest and warmest pixel
}  // namespace

std::vector<cv::Point> ExtractSilhouette(const cv::Mat& grey, const ImageBox& roi) {
  CV_Assert(grey.type() == CV_8UC1);
  cv::Rect r(0, 0, grey.cols, grey.rows);
  if (roi.width > 0 && roi.height > 0)
    r &= cv::Rect(int(std::floor(roi.x)), int(std::floor(roi.y)), int(std::ceil(roi.width)),
                  int(std::ceil(roi.height)));
  if (r.area() <= 0) return {};
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey(r), &lo, &hi);
  if (hi - lo < kMinContrast) return {};  // no warm body against a background: nothing to cut
  cv::Mat mask;
  cv::threshold(grey(r), mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, r.tl());
  if (contours.empty()) return {};
  return *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
}

bool ComputeHuFeature(const std::vector<cv::Point>& contour, HuFeature* feature) {
  if (contour.size() < 3) return false;
  const cv::Moments m = cv::moments(contour);  // m_pq, μ_pq, η_pq of Eqs. (21)–(23)
  if (!(std::abs(m.m00) > 0)) return false;
  double hu[7];
  cv::HuMoments(m, hu);
  // Each invariant is a polynomial of degree p in the η_pq of Eq. (23): h1 of degree 1, h2–h4
  // of 2, h6 of 3, h5 and h7 of 4. The p-th root (sign kept) puts all seven in the units of η,
  // of one order of magnitude, and is continuous through 0, where a symmetric pose's h5 and h7
  // sit with a random sign.
  static constexpr double kDegree[7] = {1, 2, 2, 2, 4, 3, 4};
  for (int i = 0; i < 7; ++i)
    (*feature)[i] = std::copysign(std::pow(std::abs(hu[i]), 1.0 / kDegree[i]), hu[i]);
  return true;
}

bool PoseModel::Train(const std::vector<std::string>& labels,
                      const std::vector<HuFeature>& features, std::string* error) {
  if (labels.size() != features.size() || labels.empty()) {
    *error = "pose training needs one label per feature, and at least one";
    return false;
  }
  std::map<std::string, std::vector<HuFeature>> by_label;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!by_label.count(labels[i])) order.push_back(labels[i]);
    by_label[labels[i]].push_back(features[i]);
  }
  std::vector<PoseClass> classes;
  for (const std::string& name : order) {
    const std::vector<HuFeature>& f = by_label[name];
    if (f.size() < 8) {
      *error = "pose class '" + name + "' has " + std::to_string(f.size()) +
               " samples; at least 8 are needed (7 moments: an invertible covariance)";
      return false;
    }
    PoseClass c;
    c.name = name;
    c.samples = int(f.size());
    for (const HuFeature& x : f)
      for (int i = 0; i < 7; ++i) c.mean[i] += x[i] / double(f.size());
    cv::Matx<double, 7, 7> K = cv::Matx<double, 7, 7>::zeros();  // the covariance K of Eq. (24)
    for (const HuFeature& x : f)
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j)
          K(i, j) += (x[i] - c.mean[i]) * (x[j] - c.mean[j]) / double(f.size() - 1);
    double trace = 0;
    for (int i = 0; i < 7; ++i) trace += K(i, i);
    for (int i = 0; i < 7; ++i) K(i, i) += 1e-2 * trace / 7 + 1e-12;
    bool ok = false;
    c.inv_cov = K.inv(cv::DECOMP_CHOLESKY, &ok);
    if (!ok) {
      *error = "pose class '" + name + "': its covariance is not invertible";
      return false;
    }
    classes.push_back(c);
  }
  classes_ = std::move(classes);
  return true;
}

PoseMatch PoseModel::Classify(const HuFeature& x) const {
  PoseMatch best;
  best.distance = INFINITY;
  std::string nearest;
  for (const PoseClass& c : classes_) {
    cv::Vec<double, 7> d;
    for (int i = 0; i < 7; ++i) d[i] = x[i] - c.mean[i];
    const double mahal = d.dot(c.inv_cov * d);  // Eq. (24): (x − m)ᵀ K⁻¹ (x − m)
    best.distances.push_back(mahal);
    if (mahal < best.distance) best.distance = mahal, nearest = c.name;
  }
  if (best.distance <= reject_distance) best.name = nearest;
  return best;
}

bool PoseModel::Save(const std::string& path, std::string* error) const {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) {
      *error = path + ": cannot write";
      return false;
    }
    fs << "pptrack_pose_model" << 1 << "reject_distance" << reject_distance << "classes"
       << "[";
    for (const PoseClass& c : classes_) {
      fs << "{"
         << "name" << c.name << "samples" << c.samples << "mean"
         << std::vector<double>(c.mean.begin(), c.mean.end()) << "inv_cov" << cv::Mat(c.inv_cov)
         << "}";
    }
    fs << "]";
  } catch (const cv::Exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
  return true;
}

bool PoseModel::Load(const std::string& path, std::string* error) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) {
      *error = path + ": cannot read (or not YAML / JSON)";
      return false;
    }
    if (int(fs["pptrack_pose_model"]) != 1) {
      *error = path + ": not a pptrack pose model of version 1";
      return false;
    }
    std::vector<PoseClass> classes;
    for (const cv::FileNode& n : fs["classes"]) {
      PoseClass c;
      n["name"] >> c.name;
      n["samples"] >> c.samples;
      std::vector<double> mean;
      n["mean"] >> mean;
      cv::Mat inv;
      n["inv_cov"] >> inv;
      if (c.name.empty() || mean.size() != 7 || inv.rows != 7 || inv.cols != 7 ||
          inv.type() != CV_64F) {
        *error = path + ": a class without a name, a 7-vector mean and a 7x7 inv_cov";
        return false;
      }
      std::copy(mean.begin(), mean.end(), c.mean.begin());
      c.inv_cov = cv::Matx<double, 7, 7>(inv.ptr<double>());
      classes.push_back(c);
    }
    if (classes.empty()) {
      *error = path + ": no pose classes";
      return false;
    }
    double reject = 0;
    fs["reject_distance"] >> reject;
    if (!(reject > 0)) {
      *error = path + ": reject_distance must be > 0";
      return false;
    }
    classes_ = std::move(classes);
    reject_distance = reject;
  } catch (const cv::Exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace pptrack
