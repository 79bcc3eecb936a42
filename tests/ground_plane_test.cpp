#include "filters/ground_plane.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "filters/voxel_grid.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

Cloud Voxelized(const SyntheticSceneConfig& s) {
  return VoxelGridFilter(RenderSyntheticScene(s), VoxelGridConfig{}).cloud;
}

void ExpectNear(const GroundPlane& got, const Eigen::Vector4f& truth, float max_deg, float max_m) {
  GroundPlane t;
  ASSERT_TRUE(GroundPlane::FromCoefficients(truth, &t));
  EXPECT_LT(PlaneAngleDeg(got, t), max_deg)
      << got.coeffs.transpose() << " vs " << t.coeffs.transpose();
  EXPECT_LT(std::fabs(got.coeffs[3] - t.coeffs[3]), max_m)
      << got.coeffs.transpose() << " vs " << t.coeffs.transpose();
}

// Floors seen with 0–25° of camera pitch, with noise and people/box clutter.
class GroundTilt : public ::testing::TestWithParam<float> {};

TEST_P(GroundTilt, RansacFindsTheFloor) {
  SyntheticSceneConfig s = DefaultSyntheticScene();
  s.camera_pitch_deg = GetParam();
  s.camera_roll_deg = GetParam() / 3.0f;
  s.seed = 3;
  const Cloud cloud = Voxelized(s);
  const GroundEstimate est = EstimateGroundRansac(cloud, GroundConfig{});
  ASSERT_TRUE(est.found);
  ExpectNear(est.plane, test::TrueFloor(s), 1.0f, 0.03f);
  EXPECT_GE(int(est.inliers), GroundConfig{}.min_inliers);
}

INSTANTIATE_TEST_SUITE_P(Pitch0To25Deg, GroundTilt, ::testing::Values(0.f, 5.f, 12.f, 18.f, 25.f));

TEST(Ground, PrefersTheFloorUnderALargeTableTop) {
  SyntheticSceneConfig s;
  s.camera_height_m = 1.3f;
  s.camera_pitch_deg = 15.0f;
  s.boxes = {{0.0f, 3.2f, 3.0f, 1.6f, 0.75f, {90, 70, 50}}};  // a table top filling the view
  const Cloud cloud = Voxelized(s);
  const GroundEstimate est = EstimateGroundRansac(cloud, GroundConfig{});
  ASSERT_TRUE(est.found);
  ExpectNear(est.plane, test::TrueFloor(s), 1.0f, 0.03f);
}

// A living room seen from sofa height: the floor shows as a strip near the camera and in gaps
// between the furniture beyond, while a plane tilted 20° through the floor's far edge, the table
// top and the seats behind gathers more points. The floor has nothing under it; the diagonal has
// the far floor under it.
TEST(Ground, AFloorSeenAsAStripBeatsADiagonalThroughTheClutter) {
  Cloud cloud;
  auto add = [&cloud](float x, float y, float z) {
    PointT p;
    p.x = x, p.y = y, p.z = z;
    cloud.push_back(p);
  };
  const float floor_y = 0.6f, step = 0.06f, slope = std::tan(20.0f * float(M_PI) / 180.0f);
  for (int i = 0; i * step <= 2.0f; ++i)  // floor: dense up to 2.6 m, every other row beyond
    for (int j = 0; 1.5f + j * step <= 4.5f; ++j)
      if (1.5f + j * step < 2.6f || j % 2 == 0) add(-1.0f + i * step, floor_y, 1.5f + j * step);
  for (int i = 0; i * step <= 4.0f; ++i)  // the diagonal, twice the floor's points
    for (int j = 0; 2.6f + j * step <= 4.5f; ++j)
      add(-2.0f + i * step, floor_y - slope * j * step, 2.6f + j * step);
  const GroundEstimate est = EstimateGroundRansac(cloud, GroundConfig{});
  ASSERT_TRUE(est.found);
  ExpectNear(est.plane, {0.0f, -1.0f, 0.0f, floor_y}, 1.0f, 0.03f);
}

TEST(Ground, NoFloorInViewIsNotFound) {
  SyntheticSceneConfig s;
  s.camera_pitch_deg = -30.0f;  // looking up at the wall: no floor in view
  s.wall_distance_m = 3.0f;
  const Cloud cloud = Voxelized(s);
  EXPECT_FALSE(EstimateGroundRansac(cloud, GroundConfig{}).found);
  EXPECT_FALSE(EstimateGroundRansac(Cloud{}, GroundConfig{}).found);
}

TEST(Ground, RefitConvergesFromAnOffsetPlaneAndFallsBackWithoutInliers) {
  SyntheticSceneConfig s = DefaultSyntheticScene();
  s.camera_pitch_deg = 10.0f;
  const Cloud cloud = Voxelized(s);
  GroundPlane start;
  Eigen::Vector4f off = test::TrueFloor(s);
  off[3] += 0.05f;  // 5 cm off, within the band
  ASSERT_TRUE(GroundPlane::FromCoefficients(off, &start));
  const GroundEstimate refit = RefitGround(cloud, start, GroundConfig{});
  ASSERT_TRUE(refit.found);
  ExpectNear(refit.plane, test::TrueFloor(s), 1.0f, 0.03f);

  GroundPlane far;
  Eigen::Vector4f way_off = test::TrueFloor(s);
  way_off[3] += 2.0f;  // nothing near this plane
  ASSERT_TRUE(GroundPlane::FromCoefficients(way_off, &far));
  const GroundEstimate kept = RefitGround(cloud, far, GroundConfig{});
  EXPECT_FALSE(kept.found);
  EXPECT_EQ(kept.plane.coeffs, far.coeffs);
}

TEST(Ground, ARefitMayNotDriftFromTheAnchor) {
  // A sliver of floor 1.5–2 m ahead that is 8° steeper than the plane the robot started with (what
  // a person filling the view leaves, with their feet in it): refit freely, the plane follows it;
  // anchored to the first plane, the refit is refused and the previous plane kept.
  Cloud cloud;
  const float tilt = 8.0f * float(M_PI) / 180.0f;
  for (float x = -0.5f; x <= 0.5f; x += 0.03f)
    for (float z = 1.5f; z <= 2.0f; z += 0.03f) {
      PointT p;
      p.x = x, p.z = z, p.y = 1.0f + (z - 1.75f) * std::tan(tilt);  // y down: floor 1 m below
      cloud.push_back(p);
    }
  GroundPlane start;  // the camera 1 m above a level floor
  ASSERT_TRUE(GroundPlane::FromCoefficients({0, -1, 0, 1}, &start));
  const GroundEstimate free = RefitGround(cloud, start, GroundConfig{});
  ASSERT_TRUE(free.found);
  EXPECT_NEAR(PlaneAngleDeg(free.plane, start), 8.0f, 0.5f);
  const GroundEstimate anchored = RefitGround(cloud, start, GroundConfig{}, &start);
  EXPECT_FALSE(anchored.found);
  EXPECT_EQ(anchored.plane.coeffs, start.coeffs);
  GroundConfig loose;
  loose.max_refit_deg = 10.0f;
  loose.max_refit_shift_m = 1.0f;
  EXPECT_TRUE(RefitGround(cloud, start, loose, &start).found) << "within a looser anchor";
}

TEST(Ground, AboveGroundDropsTheBand) {
  SyntheticSceneConfig s = DefaultSyntheticScene();
  const Cloud cloud = Voxelized(s);
  GroundPlane truth;
  ASSERT_TRUE(GroundPlane::FromCoefficients(test::TrueFloor(s), &truth));
  const auto above = AboveGroundIndices(cloud, truth, 0.12f);
  ASSERT_FALSE(above.empty());
  EXPECT_LT(above.size(), cloud.size());
  for (int i : above) EXPECT_GT(std::fabs(truth.HeightOf(cloud[i].getVector3fMap())), 0.12f);
}

TEST(Ground, FromCoefficientsOrientsAndRejectsBadPlanes) {
  GroundPlane p;
  ASSERT_TRUE(GroundPlane::FromCoefficients({0, 2, 0, -2}, &p));  // PCL sign: normal down
  EXPECT_NEAR(p.coeffs[1], -1.0f, 1e-6f);
  EXPECT_NEAR(p.coeffs[3], 1.0f, 1e-6f);
  EXPECT_NEAR(p.HeightOf({0, 0, 3}), 1.0f, 1e-6f);  // the camera is 1 m above the floor
  EXPECT_FALSE(GroundPlane::FromCoefficients({0, 0, 0, 1}, &p));
  EXPECT_FALSE(GroundPlane::FromCoefficients({0, NAN, 0, 1}, &p));
}

// The automatic plane of a real frame's voxels (the frame in *f).
GroundEstimate RealFrameGround(const std::string& path, Frame* f) {
  std::string error;
  EXPECT_TRUE(LoadPcdFrame(path, CameraIntrinsics{}, f, &error)) << error;
  if (!f->cloud) return {};
  return EstimateGroundRansac(VoxelGridFilter(*f->cloud, VoxelGridConfig{}).cloud, GroundConfig{});
}

TEST(Ground, AutomaticPlaneMatchesPclsManualPlaneOnRealFrame) {
  PPTRACK_REQUIRE_DATA(path, "pcl/five_people.pcd");
  Frame f;
  const GroundEstimate est = RealFrameGround(path, &f);
  ASSERT_TRUE(est.found);
  // PCL's test plane, picked by hand.
  ExpectNear(est.plane, {-0.0103586f, 0.997011f, 0.0765573f, -1.26614f}, 2.0f, 0.03f);
}

// uc3m's living room (real Kinect, camera at sofa height pitched up): floor pixels picked by eye
// at the image's bottom lie on the automatic plane (the old rule's plane, carried to this frame,
// missed them by 0.1-0.4 m).
TEST(Ground, AutomaticPlaneIsTheFloorOfARealLivingRoom) {
  PPTRACK_REQUIRE_DATA(path, "rgbd/uc3m-breast/frame_2013-10-05_15-46-05-027.pcd");
  Frame f;
  const GroundEstimate est = RealFrameGround(path, &f);
  ASSERT_TRUE(est.found);
  for (const auto& [u, v] : {std::pair{300, 470}, {100, 470}, {190, 440}, {300, 420}}) {
    const Eigen::Vector3f p = f.cloud->at(u, v).getVector3fMap();
    ASSERT_TRUE(p.allFinite()) << u << "," << v;
    EXPECT_LT(std::fabs(est.plane.HeightOf(p)), GroundConfig{}.inlier_band_m)
        << "floor pixel " << u << "," << v << " at " << p.transpose() << "; plane "
        << est.plane.coeffs.transpose();
  }
}

}  // namespace
}  // namespace pptrack
