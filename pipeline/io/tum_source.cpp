#include "pipeline/io/tum_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "pipeline/text_lines.hpp"

namespace fs = std::filesystem;

namespace pptrack {

bool ReadTumImageList(const std::string& path, std::vector<TumImage>* images, std::string* error) {
  images->clear();
  auto image = [&](int n, const std::string& line) {
    if (line.empty() || line[0] == '#') return true;
    std::istringstream ss(line);
    TumImage im;
    std::string rest;
    if (!(ss >> im.t >> im.file) || (ss >> rest) || !std::isfinite(im.t) ||
        (!images->empty() && !(im.t > images->back().t))) {
      *error = LineError(path, n, "expected 'timestamp filename' with increasing timestamps");
      return false;
    }
    images->push_back(im);
    return true;
  };
  if (!ReadLines(path, image, error)) return false;
  if (images->empty()) {
    *error = path + ": lists no image";
    return false;
  }
  return true;
}

bool IsTumSequence(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / "rgb.txt", ec) &&
         fs::is_regular_file(fs::path(dir) / "depth.txt", ec);
}

bool LoadTumFrame(const std::string& depth_png, const std::string& rgb_png,
                  const CameraIntrinsics& K, double depth_factor, Frame* frame,
                  std::string* error) {
  const cv::Mat depth = cv::imread(depth_png, cv::IMREAD_ANYDEPTH);
  if (depth.empty()) {
    *error = depth_png + ": cannot read the depth image";
    return false;
  }
  if (depth.type() != CV_16UC1) {
    *error = depth_png + ": a depth image is a 16-bit single-channel PNG";
    return false;
  }
  if (depth.cols != K.width || depth.rows != K.height) {
    *error = depth_png + ": the depth image is " + std::to_string(depth.cols) + "x" +
             std::to_string(depth.rows) + ", the intrinsics are for " + std::to_string(K.width) +
             "x" + std::to_string(K.height) +
             " (give --intrinsics fx,fy,cx,cy,width,height of this camera)";
    return false;
  }
  cv::Mat rgb;
  if (!rgb_png.empty()) {
    rgb = cv::imread(rgb_png, cv::IMREAD_COLOR);
    if (rgb.empty()) {
      *error = rgb_png + ": cannot read the colour image";
      return false;
    }
    if (rgb.size() != depth.size()) {
      *error = rgb_png + ": the colour image is not the depth image's size";
      return false;
    }
  }
  auto cloud = pcl::make_shared<Cloud>(std::uint32_t(depth.cols), std::uint32_t(depth.rows));
  cloud->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t finite = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const auto* d = depth.ptr<std::uint16_t>(v);
    const cv::Vec3b* c = rgb.empty() ? nullptr : rgb.ptr<cv::Vec3b>(v);
    for (int u = 0; u < depth.cols; ++u) {
      PointT& p = (*cloud)(std::uint32_t(u), std::uint32_t(v));
      if (d[u] == 0) {  // no return
        p.x = p.y = p.z = nan;
      } else {
        p.z = float(d[u] / depth_factor);
        p.x = (u - K.cx) * p.z / K.fx;
        p.y = (v - K.cy) * p.z / K.fy;
        ++finite;
      }
      if (c) {
        p.b = c[u][0];
        p.g = c[u][1];
        p.r = c[u][2];
      }
      p.a = 255;
    }
  }
  if (finite == 0) {
    *error = depth_png + ": no depth in the whole image";
    return false;
  }
  frame->cloud = cloud;
  frame->has_color = !rgb.empty();
  frame->intrinsics = K;
  frame->image = frame->has_color ? ImageFromCloud(*cloud, K) : RgbImage{};
  frame->name = depth_png;
  return true;
}

std::unique_ptr<TumSource> TumSource::Open(const std::string& dir,
                                           const CameraIntrinsics& intrinsics, std::string* error,
                                           double max_dt_s) {
  auto s = std::unique_ptr<TumSource>(new TumSource);
  s->dir_ = dir;
  s->intrinsics_ = intrinsics;
  if (!ReadTumImageList((fs::path(dir) / "depth.txt").string(), &s->depth_, error) ||
      !ReadTumImageList((fs::path(dir) / "rgb.txt").string(), &s->rgb_, error))
    return nullptr;
  // The colour image nearest in time to each depth image (both lists are increasing).
  std::size_t j = 0;
  for (const TumImage& d : s->depth_) {
    while (j + 1 < s->rgb_.size() &&
           std::fabs(s->rgb_[j + 1].t - d.t) <= std::fabs(s->rgb_[j].t - d.t))
      ++j;
    s->rgb_of_.push_back(std::fabs(s->rgb_[j].t - d.t) <= max_dt_s ? int(j) : -1);
  }
  return s;
}

std::string TumSource::Name(std::size_t i) const {
  return (fs::path(dir_) / depth_[i].file).string();
}

bool TumSource::Read(std::size_t i, Frame* frame, std::string* error) const {
  const std::string rgb =
      rgb_of_[i] >= 0 ? (fs::path(dir_) / rgb_[std::size_t(rgb_of_[i])].file).string() : "";
  if (!LoadTumFrame(Name(i), rgb, intrinsics_, kDepthFactor, frame, error)) return false;
  frame->index = int(i);
  frame->stamp_s = depth_[i].t;
  return true;
}

std::string TumPoseLine(double t, const Eigen::Isometry3f& T) {
  const Eigen::Quaternionf q(T.linear());
  const Eigen::Vector3f p = T.translation();
  char buf[192];
  std::snprintf(buf, sizeof(buf), "%.6f %.6f %.6f %.6f %.7f %.7f %.7f %.7f", t, p.x(), p.y(), p.z(),
                q.x(), q.y(), q.z(), q.w());
  return buf;
}

bool ReadTumPoses(const std::string& path, std::vector<std::pair<double, Eigen::Isometry3f>>* poses,
                  std::string* error) {
  poses->clear();
  auto pose = [&](int line_no, const std::string& line) {
    if (line.empty() || line[0] == '#') return true;
    std::istringstream ss(line);
    double v[8];
    for (double& x : v) ss >> x;
    std::string rest;
    // Finite, and within float range once stored (found by fuzzing: 1e50 became inf).
    const bool in_range = std::all_of(v, v + 8, [](double x) { return std::fabs(x) < 1e30; });
    if (ss.fail() || (ss >> rest) || !in_range) {
      *error = LineError(path, line_no, "expected 't tx ty tz qx qy qz qw' (finite numbers)");
      return false;
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!std::isfinite(q.norm()) || std::fabs(q.norm() - 1.0) > 1e-3) {
      *error = LineError(path, line_no, "quaternion is not of unit length");
      return false;
    }
    Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
    T.linear() = q.normalized().toRotationMatrix().cast<float>();
    T.translation() = Eigen::Vector3f(float(v[1]), float(v[2]), float(v[3]));
    poses->push_back({v[0], T});
    return true;
  };
  if (!ReadLines(path, pose, error)) return false;
  return true;
}

}  // namespace pptrack
