#include "pipeline/frame.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace pptrack {

RgbImage ImageFromCloud(const Cloud& cloud, const CameraIntrinsics& intrinsics) {
  RgbImage img;
  if (cloud.isOrganized() && cloud.height > 1) {
    img.width = int(cloud.width);
    img.height = int(cloud.height);
    img.rgb.resize(std::size_t(img.width) * img.height * 3);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      img.rgb[3 * i] = cloud[i].r;
      img.rgb[3 * i + 1] = cloud[i].g;
      img.rgb[3 * i + 2] = cloud[i].b;
    }
    return img;
  }
  img.width = intrinsics.width;
  img.height = intrinsics.height;
  img.rgb.assign(std::size_t(img.width) * img.height * 3, 0);
  std::vector<float> depth(std::size_t(img.width) * img.height, std::numeric_limits<float>::max());
  for (const auto& p : cloud) {
    if (!(p.z > 0.0f) || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const Eigen::Vector2f uv = intrinsics.Project(p.getVector3fMap());
    const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= img.width || v >= img.height) continue;
    const std::size_t k = std::size_t(v) * img.width + u;
    if (p.z >= depth[k]) continue;
    depth[k] = p.z;
    img.rgb[3 * k] = p.r;
    img.rgb[3 * k + 1] = p.g;
    img.rgb[3 * k + 2] = p.b;
  }
  return img;
}

}  // namespace pptrack
