// Google Benchmark micro-benchmarks of pptrack's hot stages beside PCL's implementations of the
// same stages, on the project's own synthetic scene (640 × 480, fixed seed) and, where the data is
// there, on the real Kinect frame five_people.pcd — issue 9. Built with the project, run on
// demand: build/tools/pptrack_microbench [--benchmark_filter=Voxel]. The thermal tracker's are on
// the real VOT-TIR birds frames (skipped when absent).
#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "filters/ground_plane.hpp"
#include "filters/voxel_grid.hpp"
#include "people/area_resize.hpp"
#include "people/color_histogram.hpp"
#include "people/dalal_triggs_hog.hpp"
#include "people/euclidean_clustering.hpp"
#include "people/hog_classifier.hpp"
#include "people/mean_shift.hpp"
#include "pipeline/frame.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/sim/synthetic_scene.hpp"
#include "tools/cli_common.hpp"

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

// five_people.pcd from $PPTRACK_DATA (or ../shared/data); empty when it is not there.
const Cloud& RealCloud() {
  static const Cloud cloud = [] {
    Frame f;
    std::string error;
    if (!LoadPcdFrame(cli::DataDir() + "/pcl/five_people.pcd", CameraIntrinsics{}, &f, &error))
      return Cloud{};
    return *f.cloud;
  }();
  return cloud;
}

const Cloud* Input(benchmark::State& state, bool real) {
  if (!real) return &TheScene().cloud;
  if (RealCloud().empty()) {
    state.SkipWithError("five_people.pcd not found (set PPTRACK_DATA)");
    return nullptr;
  }
  return &RealCloud();
}

void BM_VoxelGrid_pptrack(benchmark::State& state, bool real) {
  const Cloud* in = Input(state, real);
  if (!in) return;
  VoxelGrid grid(VoxelGridConfig{});  // keeps its scratch memory, as the detector's does
  for (auto _ : state) benchmark::DoNotOptimize(grid.Filter(*in).cloud.size());
  state.counters["points"] = double(in->size());
}
BENCHMARK_CAPTURE(BM_VoxelGrid_pptrack, synthetic, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VoxelGrid_pptrack, five_people, true)->Unit(benchmark::kMillisecond);

// The floor under any voxel grid: one pass over the cloud that reads each point, drops those out
// of the depth range and computes its voxel's integer key (folded into a sum so that the pass
// is not optimised away), with no grouping and no output (issue 23's "read + voxel key").
void BM_CloudPass_floor(benchmark::State& state, bool real) {
  const Cloud* in = Input(state, real);
  if (!in) return;
  const VoxelGridConfig c;
  const float inv = 1.0f / c.leaf_size_m;
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (const PointT& p : in->points) {
      if (!(p.z >= c.min_depth_m && p.z <= c.max_depth_m)) continue;  // NaN fails too
      const auto kx = std::int64_t(std::floor(p.x * inv)), ky = std::int64_t(std::floor(p.y * inv));
      const auto kz = std::int64_t(std::floor(p.z * inv));
      sum += std::uint64_t((kx & 0x1fffff) | (ky & 0x1fffff) << 21 | (kz & 0x1fffff) << 42);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["points"] = double(in->size());
}
BENCHMARK_CAPTURE(BM_CloudPass_floor, synthetic, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CloudPass_floor, five_people, true)->Unit(benchmark::kMillisecond);

void BM_VoxelGrid_pcl(benchmark::State& state, bool real) {
  const Cloud* in = Input(state, real);
  if (!in) return;
  const VoxelGridConfig c;
  pcl::VoxelGrid<PointT> grid;
  grid.setInputCloud(pcl::make_shared<Cloud>(*in));
  grid.setLeafSize(c.leaf_size_m, c.leaf_size_m, c.leaf_size_m);
  grid.setFilterFieldName("z");
  grid.setFilterLimits(c.min_depth_m, c.max_depth_m);
  Cloud out;
  for (auto _ : state) {
    grid.filter(out);
    benchmark::DoNotOptimize(out.size());
  }
}
BENCHMARK_CAPTURE(BM_VoxelGrid_pcl, synthetic, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VoxelGrid_pcl, five_people, true)->Unit(benchmark::kMillisecond);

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

// VOT-TIR birds (640 x 480 LWIR) from $PPTRACK_DATA (or ../shared/data), frames and truth; empty
// when it is not there.
struct Birds {
  std::vector<cv::Mat> frames;
  ImageBox first;
};
const Birds& TheBirds() {
  static const Birds b = [] {
    Birds out;
    std::string error;
    auto seq =
        ImageSequence::Open(cli::DataDir() + "/thermal/vot-tir-birds", GreyScaling{}, &error);
    if (!seq || seq->truth().empty()) return out;
    out.frames.resize(seq->size());
    for (std::size_t i = 0; i < seq->size(); ++i)
      if (!seq->Read(i, &out.frames[i], &error)) return Birds{};
    out.first = seq->truth()[0];
    return out;
  }();
  return b;
}

// The birds frames, or nullptr with the benchmark skipped when they are not there (as Input).
const Birds* BirdsInput(benchmark::State& state) {
  if (TheBirds().frames.size() < 2) {
    state.SkipWithError("vot-tir-birds not found (set PPTRACK_DATA)");
    return nullptr;
  }
  return &TheBirds();
}

// The thermal tracker's frame (multi- or single-feature; pptrack's or the thesis's) along the real
// birds sequence, started again from its first box at the end; `bench thermal` has the same beside
// OpenCV's trackers.
void BM_MeanShiftTrack_birds(benchmark::State& state, bool edges, bool thesis) {
  const Birds* in = BirdsInput(state);
  if (!in) return;
  const Birds& b = *in;
  MeanShiftConfig c = thesis ? MeanShiftConfig::Thesis() : MeanShiftConfig{};
  c.edge_feature = edges;
  MeanShiftTracker tracker(c);
  std::string error;
  std::size_t k = b.frames.size();
  for (auto _ : state) {
    if (k == b.frames.size()) {
      state.PauseTiming();
      tracker.Init(b.frames[0], b.first, &error);
      k = 1;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(tracker.Track(b.frames[k++]).rho);
  }
}
BENCHMARK_CAPTURE(BM_MeanShiftTrack_birds, multi_feature, true, false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MeanShiftTrack_birds, single_feature, false, false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MeanShiftTrack_birds, thesis_multi_feature, true, true)
    ->Unit(benchmark::kMicrosecond);

// The whole frame's feature bins against the lazy tiles one box needs (the birds target's size).
void BM_FeatureImage_whole(benchmark::State& state) {
  const Birds* in = BirdsInput(state);
  if (!in) return;
  const Birds& b = *in;
  for (auto _ : state) benchmark::DoNotOptimize(FeatureImage(b.frames[1], MeanShiftConfig{}).data);
}
BENCHMARK(BM_FeatureImage_whole)->Unit(benchmark::kMicrosecond);

void BM_FeatureImage_lazy_box(benchmark::State& state) {
  const Birds* in = BirdsInput(state);
  if (!in) return;
  const Birds& b = *in;
  LazyFeatureImage lazy;
  const cv::Rect box(int(b.first.x), int(b.first.y), int(b.first.width), int(b.first.height));
  for (auto _ : state) {
    lazy.Reset(b.frames[1], MeanShiftConfig{});
    benchmark::DoNotOptimize(lazy.Ensure(box).data);
  }
}
BENCHMARK(BM_FeatureImage_lazy_box)->Unit(benchmark::kMicrosecond);

void BM_ImageFromCloud(benchmark::State& state) {
  const Scene& s = TheScene();
  const CameraIntrinsics k;
  for (auto _ : state) benchmark::DoNotOptimize(ImageFromCloud(s.cloud, k).rgb.data());
}
BENCHMARK(BM_ImageFromCloud)->Unit(benchmark::kMicrosecond);

// HOG confirmation on the real frame five_people.pcd: one search region scaled to window size
// (89 x 179 px, 4 x 7 windows at an 8 px stride), and whole candidates (3 scales each, with the
// frame's pyramid and the resizing), OpenCV's HOGDescriptor beside pptrack's DalalTriggsHog.
const RgbImage* RealImage(benchmark::State& state) {
  static const RgbImage image = [] {
    Frame f;
    std::string error;
    if (!LoadPcdFrame(cli::DataDir() + "/pcl/five_people.pcd", CameraIntrinsics{}, &f, &error))
      return RgbImage{};
    return f.image;
  }();
  if (image.empty()) state.SkipWithError("five_people.pcd not found (set PPTRACK_DATA)");
  return image.empty() ? nullptr : &image;
}

cv::Mat SearchRegion(const RgbImage& image) {
  const cv::Mat frame(image.height, image.width, CV_8UC3,
                      const_cast<std::uint8_t*>(image.rgb.data()));
  return frame(cv::Rect(200, 120, 89, 179)).clone();
}

void BM_HogRegion_opencv(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  const cv::Mat region = SearchRegion(*image);
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  std::vector<cv::Point> hits;
  std::vector<double> scores;
  cv::setNumThreads(1);
  for (auto _ : state) {
    hog.detect(region, hits, scores, -1e9, cv::Size(8, 8));
    benchmark::DoNotOptimize(scores.data());
  }
}
BENCHMARK(BM_HogRegion_opencv)->Unit(benchmark::kMicrosecond);

void BM_HogRegion_pptrack(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  const cv::Mat region = SearchRegion(*image);
  const DalalTriggsHog hog(cv::HOGDescriptor::getDefaultPeopleDetector());
  DalalTriggsHog::Workspace ws;
  std::vector<float> scores;
  for (auto _ : state) {
    hog.ScoreWindows(region.data, region.cols, region.rows, region.step, &ws, &scores);
    benchmark::DoNotOptimize(scores.data());
  }
}
BENCHMARK(BM_HogRegion_pptrack)->Unit(benchmark::kMicrosecond);

// A person's colour model on the real frame five_people.pcd: the kernel-weighted hue-saturation
// histogram of a 120 x 300 px box, the pixels within 0.4 m of 2.5 m counting (the cloud's z read
// in place), beside OpenCV's nearest path: cvtColor to HSV and calcHist (8 x 4 bins) over the
// box with the same depth mask (no kernel weights, no grey bins).
void BM_ColorHistogram_pptrack(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  const Cloud* cloud = image ? Input(state, true) : nullptr;
  if (!cloud) return;
  const ImageBox box{260, 120, 120, 300};
  for (auto _ : state) {
    const ColorHistogram h = ComputeColorHistogram(*image, box, &(*cloud)[0].z, 2.5f,
                                                   kColorDepthToleranceM, kPointStrideFloats);
    benchmark::DoNotOptimize(h.bins.data());
  }
}
BENCHMARK(BM_ColorHistogram_pptrack)->Unit(benchmark::kMicrosecond);

void BM_ColorHistogram_opencv(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  const Cloud* cloud = image ? Input(state, true) : nullptr;
  if (!cloud) return;
  const cv::Rect box(260, 120, 120, 300);
  const cv::Mat frame(image->height, image->width, CV_8UC3,
                      const_cast<std::uint8_t*>(image->rgb.data()));
  cv::setNumThreads(1);
  cv::Mat hsv, mask(box.size(), CV_8U), hist;
  const int channels[] = {0, 1}, bins[] = {8, 4};
  const float hue[] = {0, 180}, sat[] = {51, 256};
  const float* ranges[] = {hue, sat};
  for (auto _ : state) {
    for (int v = 0; v < box.height; ++v)
      for (int u = 0; u < box.width; ++u) {
        const float z = (*cloud)[std::size_t(v + box.y) * image->width + u + box.x].z;
        mask.at<std::uint8_t>(v, u) = std::fabs(z - 2.5f) <= kColorDepthToleranceM ? 255 : 0;
      }
    cv::cvtColor(frame(box), hsv, cv::COLOR_RGB2HSV);
    cv::calcHist(&hsv, 1, channels, mask, hist, 2, bins, ranges);
    benchmark::DoNotOptimize(hist.data);
  }
}
BENCHMARK(BM_ColorHistogram_opencv)->Unit(benchmark::kMicrosecond);

// The frame as a cv::Mat (a view of its pixels).
cv::Mat FrameMat(const RgbImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
}

// The area resizing of one search region, 140 × 200 → 89 × 179 px (a candidate's scale 1):
// OpenCV's INTER_AREA and pptrack's AreaResizer, which gives the same pixels.
void BM_AreaResize_opencv(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  const cv::Mat region = FrameMat(*image)(cv::Rect(200, 120, 140, 200));
  cv::Mat out;
  cv::setNumThreads(1);
  for (auto _ : state) {
    cv::resize(region, out, cv::Size(89, 179), 0, 0, cv::INTER_AREA);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_AreaResize_opencv)->Unit(benchmark::kMicrosecond);

void BM_AreaResize_pptrack(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  const cv::Mat region = FrameMat(*image)(cv::Rect(200, 120, 140, 200));
  cv::Mat out(179, 89, CV_8UC3);
  AreaResizer resizer;
  for (auto _ : state) {
    resizer.Resize(region.data, region.cols, region.rows, region.step, out.data, out.cols, out.rows,
                   out.step);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_AreaResize_pptrack)->Unit(benchmark::kMicrosecond);

// A near person's region at the pyramid's coarsest level: 194 × 388 px of the frame's 320 × 240
// pyrDown level, reaching 80 px past its top and 74 past its bottom, → 90 × 179 px. OpenCV's
// way: the region cut with its border replicated (cv::copyMakeBorder), then INTER_AREA; pptrack's
// AreaResizer::ResizeRegion reads the border at clamped coordinates (the same pixels).
void BM_AreaResizeEdge_opencv(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  cv::Mat level;
  cv::pyrDown(FrameMat(*image), level);
  const cv::Rect r(60, -80, 194, 388), inside = r & cv::Rect(0, 0, level.cols, level.rows);
  cv::Mat cut, out;
  cv::setNumThreads(1);
  for (auto _ : state) {
    cv::copyMakeBorder(level(inside), cut, inside.y - r.y, r.br().y - inside.br().y, inside.x - r.x,
                       r.br().x - inside.br().x, cv::BORDER_REPLICATE);
    cv::resize(cut, out, cv::Size(90, 179), 0, 0, cv::INTER_AREA);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_AreaResizeEdge_opencv)->Unit(benchmark::kMicrosecond);

void BM_AreaResizeEdge_pptrack(benchmark::State& state) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  cv::Mat level;
  cv::pyrDown(FrameMat(*image), level);
  cv::Mat out(179, 90, CV_8UC3);
  AreaResizer resizer;
  for (auto _ : state) {
    resizer.ResizeRegion(level.data, level.cols, level.rows, level.step, 60, -80, 194, 388,
                         out.data, out.cols, out.rows, out.step);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_AreaResizeEdge_pptrack)->Unit(benchmark::kMicrosecond);

// Ten candidates of person size along the frame; the time per iteration is ten candidates'.
void BM_HogCandidates(benchmark::State& state, HogClassifierKind kind) {
  const RgbImage* image = RealImage(state);
  if (!image) return;
  HogConfig config;
  config.kind = kind;
  std::string error;
  const auto classifier = HogClassifier::Create(config, &error);
  std::vector<PersonCandidate> people;
  for (int i = 0; i < 10; ++i) {
    const float cx = 40.0f + 60.0f * i, h = i % 2 ? 260.0f : 170.0f;
    PersonCandidate p;
    p.center_px = {cx, 240.0f};
    p.top_px = {cx, 240.0f - h / 2};
    p.bottom_px = {cx, 240.0f + h / 2};
    people.push_back(p);
  }
  cv::setNumThreads(1);
  for (auto _ : state) benchmark::DoNotOptimize(classifier->ScoreAll(*image, people).data());
  state.SetItemsProcessed(state.iterations() * std::int64_t(people.size()));
}
BENCHMARK_CAPTURE(BM_HogCandidates, opencv, HogClassifierKind::kOpenCv)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_HogCandidates, pptrack, HogClassifierKind::kPptrack)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pptrack

BENCHMARK_MAIN();
