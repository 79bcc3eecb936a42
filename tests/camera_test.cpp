#include "people/camera.hpp"

#include <gtest/gtest.h>

#include "people/person.hpp"
#include "pipeline/frame.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

TEST(Camera, ProjectsThePrincipalPointAndScalesWithFocalLength) {
  CameraIntrinsics k;
  EXPECT_EQ(k.Project({0, 0, 2}), Eigen::Vector2f(319.5f, 239.5f));
  const Eigen::Vector2f uv = k.Project({1.0f, -0.5f, 2.0f});
  EXPECT_FLOAT_EQ(uv.x(), 319.5f + 525.0f * 0.5f);
  EXPECT_FLOAT_EQ(uv.y(), 239.5f - 525.0f * 0.25f);
  std::string error;
  EXPECT_TRUE(k.IsValid(&error));
  k.fx = 0;
  EXPECT_FALSE(k.IsValid(&error));
}

TEST(Camera, CandidateBoxSpansHeadToFootAndIsHalfAsWide) {
  GroundPlane g;  // 1 m below the camera
  PersonCandidate p;
  p.foot = {0.5f, 1.0f, 3.0f};
  p.height_m = 1.8f;
  p.top = p.foot + g.Normal() * p.height_m;
  ProjectCandidate(CameraIntrinsics{}, &p);
  EXPECT_NEAR(p.top_px.y(), 239.5f + 525.0f * (-0.8f / 3.0f), 1e-3f);
  EXPECT_NEAR(p.bottom_px.y(), 239.5f + 525.0f * (1.0f / 3.0f), 1e-3f);
  EXPECT_NEAR(p.box.height, 525.0f * 1.8f / 3.0f, 1e-3f);
  EXPECT_NEAR(p.box.width, p.box.height / 2, 1e-3f);
  EXPECT_NEAR(p.box.x + p.box.width / 2, 319.5f + 525.0f * 0.5f / 3.0f, 1e-3f);
}

TEST(Frame, OrganizedCloudGivesItsPixels) {
  const Cloud c = RenderSyntheticScene(DefaultSyntheticScene());
  const RgbImage img = ImageFromCloud(c, CameraIntrinsics{});
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  EXPECT_EQ(img.At(100, 200)[0], c(100, 200).r);
  EXPECT_EQ(img.At(100, 200)[2], c(100, 200).b);
}

TEST(Frame, UnorganizedCloudIsProjectedWithTheIntrinsics) {
  SyntheticSceneConfig s = DefaultSyntheticScene();
  s.noise_coeff = 0;  // exact depths: every point lands back on its own pixel
  const Cloud exact = RenderSyntheticScene(s);
  Cloud exact_flat;
  for (const auto& p : exact)
    if (std::isfinite(p.z)) exact_flat.push_back(p);  // push_back: one row, unorganized
  ASSERT_EQ(exact_flat.height, 1u);
  const RgbImage img = ImageFromCloud(exact_flat, CameraIntrinsics{});
  ASSERT_EQ(img.width, 640);
  int same = 0, total = 0;
  for (int v = 0; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 7) {
      if (!std::isfinite(exact(u, v).z)) continue;
      ++total;
      same += img.At(u, v)[0] == exact(u, v).r && img.At(u, v)[1] == exact(u, v).g;
    }
  }
  EXPECT_GT(same, total * 99 / 100);
}

}  // namespace
}  // namespace pptrack
