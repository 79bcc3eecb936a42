#include "people/euclidean_clustering.hpp"

#include <gtest/gtest.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <set>

#include "filters/ground_plane.hpp"
#include "filters/voxel_grid.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

std::set<std::vector<int>> PclClusters(const Cloud& cloud, const std::vector<int>& indices,
                                       const ClusterConfig& c) {
  auto ptr = pcl::make_shared<Cloud>(cloud);
  auto idx = pcl::make_shared<pcl::Indices>(indices.begin(), indices.end());
  auto tree = pcl::make_shared<pcl::search::KdTree<PointT>>();
  tree->setInputCloud(ptr, idx);
  pcl::EuclideanClusterExtraction<PointT> ec;
  ec.setClusterTolerance(c.tolerance_m);
  ec.setMinClusterSize(c.min_points);
  ec.setMaxClusterSize(c.max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(ptr);
  ec.setIndices(idx);
  std::vector<pcl::PointIndices> out;
  ec.extract(out);
  std::set<std::vector<int>> s;
  for (auto& c : out) {
    std::vector<int> v(c.indices.begin(), c.indices.end());
    std::sort(v.begin(), v.end());
    s.insert(v);
  }
  return s;
}

void ExpectSameAsPcl(const Cloud& cloud, const std::vector<int>& above, const ClusterConfig& c) {
  const auto ours = EuclideanClusters(cloud, above, c);
  const auto theirs = PclClusters(cloud, above, c);
  ASSERT_FALSE(theirs.empty());
  EXPECT_EQ(std::set<std::vector<int>>(ours.begin(), ours.end()), theirs);
  for (std::size_t i = 1; i < ours.size(); ++i) EXPECT_GE(ours[i - 1].size(), ours[i].size());
}

std::vector<int> AboveFloor(const Cloud& cloud, const Eigen::Vector4f& floor) {
  GroundPlane g;
  GroundPlane::FromCoefficients(floor, &g);
  return AboveGroundIndices(cloud, g, 0.12f);
}

TEST(EuclideanClustering, MatchesPclOnSyntheticPeople) {
  const SyntheticSceneConfig s = DefaultSyntheticScene();
  const Cloud cloud = VoxelGridFilter(RenderSyntheticScene(s), VoxelGridConfig{}).cloud;
  const auto above = AboveFloor(cloud, test::TrueFloor(s));
  ExpectSameAsPcl(cloud, above, ClusterConfig{});
  ClusterConfig small;
  small.min_points = 1;
  small.tolerance_m = 0.07f;
  ExpectSameAsPcl(cloud, above, small);
}

TEST(EuclideanClustering, MatchesPclOnRealFrame) {
  PPTRACK_REQUIRE_DATA(path, "pcl/five_people.pcd");
  Frame f;
  std::string error;
  ASSERT_TRUE(LoadPcdFrame(path, CameraIntrinsics{}, &f, &error)) << error;
  const Cloud cloud = VoxelGridFilter(*f.cloud, VoxelGridConfig{}).cloud;
  const auto above = AboveFloor(cloud, {-0.0103586f, 0.997011f, 0.0765573f, -1.26614f});
  ExpectSameAsPcl(cloud, above, ClusterConfig{});
}

TEST(EuclideanClustering, SeparatesByToleranceAndSizeLimits) {
  Cloud c;
  auto add_line = [&](float x0, int n, float step) {
    for (int i = 0; i < n; ++i) {
      PointT p;
      p.x = x0 + i * step;
      p.y = 0;
      p.z = 2;
      c.push_back(p);
    }
  };
  add_line(0.0f, 10, 0.05f);  // 10 points, 5 cm apart
  add_line(2.0f, 40, 0.05f);  // 40 points
  add_line(5.0f, 10, 0.20f);  // 10 isolated points (20 cm apart)
  std::vector<int> all(c.size());
  for (int i = 0; i < int(c.size()); ++i) all[i] = i;
  ClusterConfig cfg;
  cfg.tolerance_m = 0.1f;
  cfg.min_points = 5;
  cfg.max_points = 30;
  const auto clusters = EuclideanClusters(c, all, cfg);
  ASSERT_EQ(clusters.size(), 1u);  // the 40-point line is too big, the isolated points too small
  EXPECT_EQ(clusters[0].size(), 10u);
  EXPECT_TRUE(EuclideanClusters(c, {}, cfg).empty());
}

// The built-in scene's points with a copy of them 4 km away, and one 400 m up: the cells' box no
// longer fits 32 bits, so the cells are keyed by their coordinates and sorted another way; the
// clusters are still PCL's, the far ones apart from the near ones.
TEST(EuclideanClustering, MatchesPclOverAWideExtent) {
  const SyntheticSceneConfig s = DefaultSyntheticScene();
  Cloud cloud = VoxelGridFilter(RenderSyntheticScene(s), VoxelGridConfig{}).cloud;
  const auto near = AboveFloor(cloud, test::TrueFloor(s));
  const std::size_t n = cloud.size();
  std::vector<int> all = near;
  for (const Eigen::Vector3f& shift :
       {Eigen::Vector3f(4000, 4000, 0), Eigen::Vector3f(0, 0, 400)}) {
    for (int i : near) {
      PointT p = cloud[i];
      p.getVector3fMap() += shift;
      all.push_back(int(cloud.size()));
      cloud.push_back(p);
    }
  }
  ASSERT_GT(cloud.size(), n);
  ExpectSameAsPcl(cloud, all, ClusterConfig{});
  EXPECT_EQ(EuclideanClusters(cloud, all, ClusterConfig{}).size(),
            3 * EuclideanClusters(cloud, near, ClusterConfig{}).size());
}

}  // namespace
}  // namespace pptrack
