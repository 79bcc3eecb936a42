#pragma once
// Helpers shared by the tests: where the real recordings are, and generated scenes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "pipeline/frame.hpp"
#include "pipeline/sim/synthetic_scene.hpp"

namespace pptrack::test {

/// `$PPTRACK_DATA/rel` or `../shared/data/rel`; empty when the file is absent.
inline std::string DataFile(const std::string& rel) {
  const char* env = std::getenv("PPTRACK_DATA");
  const std::string dir = (env && *env) ? env : PPTRACK_DEFAULT_DATA_DIR;
  const std::string path = dir + "/" + rel;
  return std::filesystem::exists(path) ? path : std::string();
}

/// Skips the calling test, with a message, when a real recording is absent.
#define PPTRACK_REQUIRE_DATA(var, rel)                    \
  const std::string var = ::pptrack::test::DataFile(rel); \
  if (var.empty())                                        \
  GTEST_SKIP() << "real data absent: " rel                \
                  " (set PPTRACK_DATA or put "            \
                  "../shared/data beside the checkout)"

/// The camera-frame floor of a synthetic scene (pitch/roll as rendered), PCL-style a,b,c,d with
/// the normal pointing up.
inline Eigen::Vector4f TrueFloor(const SyntheticSceneConfig& s) {
  const float pitch = s.camera_pitch_deg * float(M_PI) / 180.0f;
  const float roll = s.camera_roll_deg * float(M_PI) / 180.0f;
  Eigen::Matrix3f R;  // world from camera, as the renderer builds it
  R.col(0) = Eigen::Vector3f(1, 0, 0);
  R.col(1) = Eigen::Vector3f(0, -std::cos(pitch), -std::sin(pitch));
  R.col(2) = Eigen::Vector3f(0, -std::sin(pitch), std::cos(pitch));
  R = R * Eigen::AngleAxisf(roll, Eigen::Vector3f::UnitZ()).matrix();
  const Eigen::Vector3f n_camera = R.transpose() * Eigen::Vector3f::UnitY();
  Eigen::Vector4f abcd;
  abcd << n_camera, s.camera_height_m;
  return abcd;
}

/// A rendered frame with its colour image.
inline Frame RenderFrame(const SyntheticSceneConfig& s) {
  Frame f;
  f.cloud = pcl::make_shared<Cloud>(RenderSyntheticScene(s));
  f.has_color = true;
  f.intrinsics = s.intrinsics;
  f.image = ImageFromCloud(*f.cloud, f.intrinsics);
  f.name = "synthetic";
  return f;
}

}  // namespace pptrack::test
