#include "filters/voxel_grid.hpp"

#include <gtest/gtest.h>
#include <pcl/filters/voxel_grid.h>

#include <limits>
#include <random>

#include "pipeline/io/pcd_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

Cloud PclVoxelGrid(const Cloud& in, const VoxelGridConfig& c) {
  pcl::VoxelGrid<PointT> grid;
  auto ptr = pcl::make_shared<Cloud>(in);
  grid.setInputCloud(ptr);
  grid.setLeafSize(c.leaf_size_m, c.leaf_size_m, c.leaf_size_m);
  grid.setFilterFieldName("z");
  grid.setFilterLimits(c.min_depth_m, c.max_depth_m);
  Cloud out;
  grid.filter(out);
  return out;
}

/// Same voxels in the same order; centroids equal up to float summation order, colours to 1.
void ExpectSameAsPcl(const Cloud& in, const VoxelGridConfig& c) {
  const VoxelGridResult ours = VoxelGridFilter(in, c);
  ASSERT_TRUE(ours.error.empty()) << ours.error;
  const Cloud theirs = PclVoxelGrid(in, c);
  ASSERT_EQ(ours.cloud.size(), theirs.size());
  ASSERT_GT(theirs.size(), 0u);
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    const PointT &a = ours.cloud[i], &b = theirs[i];
    ASSERT_NEAR(a.x, b.x, 1e-5f) << "voxel " << i;
    ASSERT_NEAR(a.y, b.y, 1e-5f) << "voxel " << i;
    ASSERT_NEAR(a.z, b.z, 1e-5f) << "voxel " << i;
    ASSERT_LE(std::abs(int(a.r) - int(b.r)), 1) << "voxel " << i;
    ASSERT_LE(std::abs(int(a.g) - int(b.g)), 1) << "voxel " << i;
    ASSERT_LE(std::abs(int(a.b) - int(b.b)), 1) << "voxel " << i;
  }
}

TEST(VoxelGrid, MatchesPclOnSyntheticScene) {
  const Cloud scene = RenderSyntheticScene(DefaultSyntheticScene());
  ExpectSameAsPcl(scene, VoxelGridConfig{});
  VoxelGridConfig fine;
  fine.leaf_size_m = 0.02f;
  fine.max_depth_m = 8.0f;
  ExpectSameAsPcl(scene, fine);
}

TEST(VoxelGrid, MatchesPclOnRandomCloudWithNaNsAndNegativeCoordinates) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  Cloud c;
  for (int i = 0; i < 20000; ++i) {
    PointT p;
    p.x = u(rng);
    p.y = u(rng);
    p.z = u(rng) + 3.0f;
    p.r = std::uint8_t(rng());
    p.g = std::uint8_t(rng());
    p.b = std::uint8_t(rng());
    if (i % 17 == 0) p.x = std::numeric_limits<float>::quiet_NaN();
    c.push_back(p);
  }
  c.is_dense = false;  // it holds NaNs (PCL trusts is_dense and would bin them)
  VoxelGridConfig cfg;
  cfg.leaf_size_m = 0.1f;
  cfg.min_depth_m = 0.5f;
  ExpectSameAsPcl(c, cfg);
}

TEST(VoxelGrid, MatchesPclOnRealKinectFrame) {
  PPTRACK_REQUIRE_DATA(path, "pcl/five_people.pcd");
  Frame f;
  std::string error;
  ASSERT_TRUE(LoadPcdFrame(path, CameraIntrinsics{}, &f, &error)) << error;
  ExpectSameAsPcl(*f.cloud, VoxelGridConfig{});
  VoxelGridConfig all_range;
  all_range.max_depth_m = 50.0f;
  ExpectSameAsPcl(*f.cloud, all_range);
}

TEST(FloorToInt, EqualsStdFloorAroundEveryIntegerAndOverAWideRange) {
  for (int i = -70000; i <= 70000; ++i) {  // each integer and the floats either side of it
    const float f = float(i);
    for (float v : {std::nextafter(f, -1e9f), f, std::nextafter(f, 1e9f), f + 0.5f})
      ASSERT_EQ(FloorToInt(v), std::int32_t(std::floor(v))) << v;
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> wide(-2e9f, 2e9f), narrow(-3.0f, 3.0f);
  for (int k = 0; k < 200000; ++k) {
    const float a = wide(rng), b = narrow(rng), c = narrow(rng) * 1e-6f;
    ASSERT_EQ(FloorToInt(a), std::int32_t(std::floor(a))) << a;
    ASSERT_EQ(FloorToInt(b), std::int32_t(std::floor(b))) << b;
    ASSERT_EQ(FloorToInt(c), std::int32_t(std::floor(c))) << c;
  }
  EXPECT_EQ(FloorToInt(-0.0f), 0);
}

TEST(VoxelGrid, CountsWhatItDrops) {
  Cloud c;
  PointT p;
  p.x = 0;
  p.y = 0;
  p.z = 1;
  c.push_back(p);
  p.z = 9;  // beyond max depth
  c.push_back(p);
  p.x = std::numeric_limits<float>::quiet_NaN();
  c.push_back(p);
  const VoxelGridResult r = VoxelGridFilter(c, VoxelGridConfig{});
  EXPECT_EQ(r.points_in, 3u);
  EXPECT_EQ(r.points_finite, 2u);
  EXPECT_EQ(r.points_in_range, 1u);
  EXPECT_EQ(r.cloud.size(), 1u);
}

TEST(VoxelGrid, EmptyAndAllNaNGiveEmptyClouds) {
  EXPECT_TRUE(VoxelGridFilter(Cloud{}, VoxelGridConfig{}).cloud.empty());
  Cloud nan_cloud(10, 10);
  for (auto& p : nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  const VoxelGridResult r = VoxelGridFilter(nan_cloud, VoxelGridConfig{});
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_TRUE(r.error.empty());
}

TEST(VoxelGrid, IndexOverflowIsAnErrorNotACrash) {
  Cloud c;
  PointT p;
  p.x = -1000;
  p.y = -1000;
  p.z = 0;
  c.push_back(p);
  p.x = 1000;
  p.y = 1000;
  p.z = 4;
  c.push_back(p);
  VoxelGridConfig cfg;
  cfg.leaf_size_m = 0.001f;
  const VoxelGridResult r = VoxelGridFilter(c, cfg);
  EXPECT_FALSE(r.error.empty());
}

TEST(VoxelGrid, ConfigValidation) {
  std::string error;
  VoxelGridConfig c;
  EXPECT_TRUE(c.IsValid(&error));
  c.leaf_size_m = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("leaf_size_m"), std::string::npos);
  c = VoxelGridConfig{};
  c.max_depth_m = -1;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("max_depth_m"), std::string::npos);
}

}  // namespace
}  // namespace pptrack
