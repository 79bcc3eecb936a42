#include "pipeline/io/depth_image.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace pptrack {

namespace {

// Sample u of a row: typed loads when the image is aligned for T (drivers' and ROS's buffers
// are), else a byte copy (a row step need not be a multiple of the sample size).
template <typename T, bool kAligned>
T Sample(const std::uint8_t* row, int u) {
  if constexpr (kAligned) {
    return reinterpret_cast<const T*>(row)[u];
  } else {
    T v;
    std::memcpy(&v, row + sizeof(T) * std::size_t(u), sizeof(T));
    return v;
  }
}

template <typename T, bool kAligned>
void Convert(const DepthImageView& depth, const ColourImageView& colour, const CameraIntrinsics& k,
             Cloud* cloud) {
  const int w = depth.width, h = depth.height;
  const float fx_inv = 1.0f / k.fx, fy_inv = 1.0f / k.fy;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int r = colour.bgr ? 2 : 0, b = colour.bgr ? 0 : 2;
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* row = depth.data + std::size_t(v) * depth.step;
    const std::uint8_t* c = colour.data ? colour.data + std::size_t(v) * colour.step : nullptr;
    PointT* out = &(*cloud)[std::size_t(v) * std::size_t(w)];
    for (int u = 0; u < w; ++u) {
      PointT& p = out[u];
      float z;
      if constexpr (std::is_same_v<T, std::uint16_t>) {
        z = float(Sample<T, kAligned>(row, u)) * depth.scale;
      } else {
        z = Sample<T, kAligned>(row, u);
        if (!std::isfinite(z)) z = 0.0f;
      }
      if (z != 0.0f) {
        p.z = z;
        p.x = (float(u) - k.cx) * p.z * fx_inv;
        p.y = (float(v) - k.cy) * p.z * fy_inv;
      } else {
        p.x = p.y = p.z = nan;
      }
      if (c) {
        const std::uint8_t* px = c + 3 * std::size_t(u);
        p.r = px[r];
        p.g = px[1];
        p.b = px[b];
      }
      p.a = 255;
    }
  }
}

template <typename T>
void ConvertAny(const DepthImageView& depth, const ColourImageView& colour,
                const CameraIntrinsics& k, Cloud* cloud) {
  const bool aligned = reinterpret_cast<std::uintptr_t>(depth.data) % alignof(T) == 0 &&
                       depth.step % alignof(T) == 0;
  if (aligned)
    Convert<T, true>(depth, colour, k, cloud);
  else
    Convert<T, false>(depth, colour, k, cloud);
}

}  // namespace

Cloud::Ptr DepthImageToCloud(const DepthImageView& depth, const ColourImageView& colour,
                             const CameraIntrinsics& k) {
  auto cloud = std::make_shared<Cloud>(std::uint32_t(depth.width), std::uint32_t(depth.height));
  cloud->is_dense = false;
  if (depth.type == DepthImageView::Type::kU16)
    ConvertAny<std::uint16_t>(depth, colour, k, cloud.get());
  else
    ConvertAny<float>(depth, colour, k, cloud.get());
  return cloud;
}

}  // namespace pptrack
