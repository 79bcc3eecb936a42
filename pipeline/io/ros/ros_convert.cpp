#include "pipeline/io/ros/ros_convert.hpp"

#include <pcl/PCLPointCloud2.h>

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
