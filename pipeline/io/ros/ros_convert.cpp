#include "pipeline/io/ros/ros_convert.hpp"

#include <pcl/PCLPointCloud2.h>

#include <algorithm>
#include <cmath>

#include "pipeline/io/depth_image.hpp"
#include "pipeline/io/pcd_source.hpp"

namespace pptrack {
namespace {

bool ToBlob(sensor_msgs::PointCloud2& m, pcl::PCLPointCloud2* blob, std::string* why) {
  if (m.is_bigendian) {
    *why = "a big-endian PointCloud2 (not read)";
    return false;
  }
  blob->height = m.height;
  blob->width = m.width;
  blob->is_bigendian = false;
  blob->point_step = m.point_step;
  blob->row_step = m.row_step;
  blob->is_dense = m.is_dense;
  blob->fields.clear();
  for (const auto& f : m.fields) {
    pcl::PCLPointField p;
    p.name = f.name;
    p.offset = f.offset;
    p.datatype = f.datatype;
    p.count = f.count;
    blob->fields.push_back(p);
  }
  blob->data.swap(m.data);
  return true;
}

std::string Size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

bool FrameFromPointCloud2(sensor_msgs::PointCloud2& m, const std::string& name,
                          const CameraIntrinsics& k, Frame* frame, std::string* error) {
  pcl::PCLPointCloud2 blob;
  std::string why;
  if (!ToBlob(m, &blob, &why)) {
    *error = name + ": " + why;
    return false;
  }
  Frame f;
  if (!FrameFromCloudBlob(blob, name, "PointCloud2", k, &f, error)) return false;
  f.stamp_s = m.header.stamp.toSec();
  *frame = std::move(f);
  return true;
}

bool IsDepthEncoding(const std::string& e) { return e == "16UC1" || e == "mono16" || e == "32FC1"; }
bool IsColourEncoding(const std::string& e) { return e == "rgb8" || e == "bgr8"; }

std::string ImageProblem(const sensor_msgs::Image& m, int bytes_per_pixel) {
  if (m.is_bigendian && bytes_per_pixel != 3) return "a big-endian image (not read)";
  if (m.width == 0 || m.height == 0) return "an empty image";
  if (m.step < std::uint64_t(m.width) * std::uint64_t(bytes_per_pixel))
    return "rows of " + std::to_string(m.step) + " bytes, " + std::to_string(m.width) +
           " pixels need " + std::to_string(std::uint64_t(m.width) * bytes_per_pixel);
  if (m.data.size() < std::uint64_t(m.step) * m.height)
    return std::to_string(m.data.size()) + " bytes of data, " + std::to_string(m.height) +
           " rows need " + std::to_string(std::uint64_t(m.step) * m.height);
  return "";
}

bool IntrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& m, CameraIntrinsics* k,
                              std::string* why) {
  if (!(m.K[0] > 0) || !(m.K[4] > 0) || m.width == 0 || m.height == 0) {
    *why = "no usable camera matrix K and size";
    return false;
  }
  *k = {float(m.K[0]), float(m.K[4]), float(m.K[2]), float(m.K[5]), int(m.width), int(m.height)};
  return true;
}

bool FrameFromDepthImage(const sensor_msgs::Image& d, const sensor_msgs::Image* colour,
                         const CameraIntrinsics& k, const std::string& name, Frame* frame,
                         std::string* error) {
  if (!IsDepthEncoding(d.encoding)) {
    *error =
        name + ": a '" + d.encoding + "' image; a depth image is 16UC1 or mono16 (mm) or 32FC1 (m)";
    return false;
  }
  const bool f32 = d.encoding == "32FC1";
  std::string problem = ImageProblem(d, f32 ? 4 : 2);
  if (problem.empty() && (int(d.width) != k.width || int(d.height) != k.height))
    problem = "a " + Size(int(d.width), int(d.height)) + " image, the camera is " +
              Size(k.width, k.height);
  if (!problem.empty()) {
    *error = name + ": " + problem;
    return false;
  }
  const DepthImageView depth{d.data.data(),
                             d.step,
                             int(d.width),
                             int(d.height),
                             f32 ? DepthImageView::Type::kF32 : DepthImageView::Type::kU16,
                             0.001f};
  ColourImageView rgb;
  if (colour) rgb = {colour->data.data(), colour->step, colour->encoding == "bgr8"};
  Frame f;
  f.intrinsics = k;
  f.cloud = DepthImageToCloud(depth, rgb, k);
  if (!std::any_of(f.cloud->begin(), f.cloud->end(),
                   [](const PointT& p) { return std::isfinite(p.z); })) {
    *error = name + ": no depth in the whole image";
    return false;
  }
  f.has_color = colour != nullptr;
  f.image = ImageFromCloud(*f.cloud, f.intrinsics);
  f.stamp_s = d.header.stamp.toSec();
  *frame = std::move(f);
  return true;
}

std::string FrameId(const std::string& id) {
  return !id.empty() && id[0] == '/' ? id.substr(1) : id;
}

Eigen::Isometry3d FromRos(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return T;
}

geometry_msgs::Transform ToRos(const Eigen::Isometry3d& T) {
  geometry_msgs::Transform t;
  const Eigen::Quaterniond q(T.linear());
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  t.translation.x = T.translation().x();
  t.translation.y = T.translation().y();
  t.translation.z = T.translation().z();
  return t;
}

}  // namespace pptrack
