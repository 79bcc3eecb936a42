// Google Benchmark micro-benchmarks of pptrack's hot stages beside PCL's implementations of the
// same stages, on the project's own synthetic scene (640 × 480, fixed seed) — issue 9. Built with
// the project, run on demand: build/tools/pptrack_microbench [--benchmark_filter=Voxel].
#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "filters/ground_plane.hpp"
#include "filters/voxel_grid.hpp"
#include "people/euclidean_clustering.hpp"
#include "pipeline/frame.hpp"
#include "pipeline/synthetic_scene.hpp"

namespace pptrack {
namespace {

// The built-in scene (five people on a floor), its voxel cloud and the points above the ground.
struct Scene {
  Cloud cloud, voxels;
  std::vector<int> above;
  GroundPlane ground;
  VoxelGridConfig voxel;
  ClusterConfig cluster;
  Scene() {
    cloud = RenderSyntheticScene(DefaultSyntheticScene());
    voxels = VoxelGridFilter(cloud, voxel).cloud;
    const GroundEstimate g = EstimateGroundRansac(voxels, GroundConfig{});
    ground = g.plane;
    above = AboveGroundIndices(voxels, ground, 0.12f);
  }
};

const Scene& TheScene() {
  static const Scene s;
  return s;
}

void BM_VoxelGrid_pptrack(benchmark::State& state) {
  const Scene& s = TheScene();
  VoxelGrid grid(s.voxel);  // keeps its scratch memory, as the detector's does
  for (auto _ : state) benchmark::DoNotOptimize(grid.Filter(s.cloud).cloud.size());
  state.counters["points"] = double(s.cloud.size());
}
BENCHMARK(BM_VoxelGrid_pptrack)->Unit(benchmark::kMillisecond);

void BM_VoxelGrid_pcl(benchmark::State& state) {
  const Scene& s = TheScene();
  auto in = pcl::make_shared<Cloud>(s.cloud);
  pcl::VoxelGrid<PointT> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(s.voxel.leaf_size_m, s.voxel.leaf_size_m, s.voxel.leaf_size_m);
  grid.setFilterFieldName("z");
  grid.setFilterLimits(s.voxel.min_depth_m, s.voxel.max_depth_m);
  Cloud out;
  for (auto _ : state) {
    grid.filter(out);
    benchmark::DoNotOptimize(out.size());
  }
}
BENCHMARK(BM_VoxelGrid_pcl)->Unit(benchmark::kMillisecond);

void BM_GroundRefit_pptrack(benchmark::State& state) {
  const Scene& s = TheScene();
  for (auto _ : state)
    benchmark::DoNotOptimize(RefitGround(s.voxels, s.ground, GroundConfig{}).inliers);
}
BENCHMARK(BM_GroundRefit_pptrack)->Unit(benchmark::kMicrosecond);

void BM_EuclideanClusters_pptrack(benchmark::State& state) {
  const Scene& s = TheScene();
  for (auto _ : state) benchmark::DoNotOptimize(EuclideanClusters(s.voxels, s.above, s.cluster));
  state.counters["points"] = double(s.above.size());
}
BENCHMARK(BM_EuclideanClusters_pptrack)->Unit(benchmark::kMicrosecond);

void BM_EuclideanClusters_pcl(benchmark::State& state) {
  const Scene& s = TheScene();
  auto cloud = pcl::make_shared<Cloud>(s.voxels);
  auto idx = pcl::make_shared<pcl::Indices>(s.above.begin(), s.above.end());
  for (auto _ : state) {
    // The k-d tree is part of PCL's clustering: PeopleDetection builds it every frame.
    auto tree = pcl::make_shared<pcl::search::KdTree<PointT>>();
    tree->setInputCloud(cloud, idx);
    pcl::EuclideanClusterExtraction<PointT> ec;
    ec.setClusterTolerance(s.cluster.tolerance_m);
    ec.setMinClusterSize(s.cluster.min_points);
    ec.setMaxClusterSize(s.cluster.max_points);
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    ec.setIndices(idx);
    std::vector<pcl::PointIndices> out;
    ec.extract(out);
    benchmark::DoNotOptimize(out.size());
  }
}
BENCHMARK(BM_EuclideanClusters_pcl)->Unit(benchmark::kMicrosecond);

void BM_ImageFromCloud(benchmark::State& state) {
  const Scene& s = TheScene();
  const CameraIntrinsics k;
  for (auto _ : state) benchmark::DoNotOptimize(ImageFromCloud(s.cloud, k).rgb.data());
}
BENCHMARK(BM_ImageFromCloud)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pptrack

BENCHMARK_MAIN();
