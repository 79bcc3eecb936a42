// `pptrack bench detect`: pptrack's detector and PCL's GroundBasedPeopleDetectionApp on the same
// frames, same settings, same process; medians over repeats.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "pipeline/bench/clustering_measure.hpp"
#include "pipeline/bench/detect_bench.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/people_detector.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct BenchArgs {
  std::vector<std::string> clouds;
  int repeats = 20;
  double match_m = 0.10;
  Settings settings;  // the detector's sections
};

int RunBench(BenchArgs args) {
  const std::string data = DataDir();
  if (args.clouds.empty()) args.clouds.push_back(data + "/pcl/five_people.pcd");
  Settings& opt = args.settings;
  std::string& svm = opt.tracking.detection.hog.svm_path;
  if (svm.empty()) svm = data + "/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  if (opt.classifier == "none") {
    std::cerr << "pptrack bench detect: both detectors confirm with HOG; --classifier none does "
                 "not compare like with like\n";
    return 2;
  }
  if (args.repeats < 1) {
    std::cerr << "pptrack bench detect: --repeats must be >= 1\n";
    return 2;
  }
  TrackingConfig resolved;
  std::string error;
  if (!opt.Resolve(&resolved, &error)) {
    std::cerr << "pptrack bench detect: " << error << "\n";
    return 2;
  }
  const PipelineConfig& config = resolved.detection;
  const ReferenceConfig rc = ReferenceConfigFor(config, config.intrinsics, svm);
  auto reference = PclReferenceDetector::Create(rc, &error);
  if (!reference) {
    std::cerr << "pptrack bench detect: " << error << "\n";
    return 2;
  }
  // Each detector's people: above its own classifier's threshold (PCL's app always uses PCL's SVM).
  const double min_conf = std::isnan(config.min_confidence)
                              ? DefaultHogBounds(config.hog.kind).min_confidence
                              : config.min_confidence;
  const double pcl_min_conf = DefaultHogBounds(HogClassifierKind::kPcl).min_confidence;
  int status = 0;
  for (const std::string& path : args.clouds) {
    Frame frame;
    if (!LoadPcdFrame(path, config.intrinsics, &frame, &error)) {
      std::cerr << "pptrack bench detect: " << error << "\n";
      status = 1;
      continue;
    }
    // One ground plane for both: the user's, PCL's test plane for five_people.pcd, else ours.
    PipelineConfig cfg = config;
    if (!cfg.ground_coeffs && fs::path(path).filename() == "five_people.pcd")
      cfg.ground_coeffs = Eigen::Vector4f(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f);
    if (!cfg.ground_coeffs) {
      auto probe = PeopleDetector::Create(cfg, &error);
      const DetectionResult r = probe->Detect(frame);
      if (!r.ok) {
        std::cerr << "pptrack bench detect: " << path << ": " << r.error << "\n";
        status = 1;
        continue;
      }
      cfg.ground_coeffs = r.ground.coeffs;
    }
    auto detector = PeopleDetector::Create(cfg, &error);
    if (!detector) {
      std::cerr << "pptrack bench detect: " << error << "\n";
      return 2;
    }
    DetectBenchFigures f;
    if (!MeasureDetectors(frame, *detector, *reference, args.repeats, &f, &error)) {
      std::cerr << "pptrack bench detect: " << error << "\n";
      return 2;
    }
    const DetectionResult& ours = f.result;
    const std::vector<ReferencePerson>& theirs = f.theirs;
    std::vector<Eigen::Vector3f> our_feet, their_feet;
    for (const auto& p : ours.people) our_feet.push_back(p.foot);
    for (const auto& p : theirs)
      if (p.confidence > pcl_min_conf) their_feet.push_back(p.foot);
    const int matched = CountMatchedFeet(our_feet, their_feet, args.match_m);
    const double ours_ms = f.ours, pcl_ms = f.pcl;

    std::printf("%s: %zu points, %d repeats, one ground plane for both, pptrack HOG: %s\n",
                path.c_str(), frame.cloud->size(), args.repeats,
                config.hog.kind == HogClassifierKind::kPcl ? "PCL's SVM (as PCL's app)"
                                                           : "OpenCV's people detector");
    std::printf("  %-26s %10s\n", "stage (median)", "ms");
    std::printf("  %-26s %10.3f\n", "image from cloud", f.image);
    std::printf("  %-26s %10.3f\n", "voxel grid + range crop", f.voxel);
    std::printf("  %-26s %10.3f\n", "ground removal + refit", f.ground);
    std::printf("  %-26s %10.3f\n", "euclidean clustering", f.cluster);
    std::printf("  %-26s %10.3f\n", "head sub-clustering", f.subcluster);
    std::printf("  %-26s %10.3f\n", "HOG confirmation", f.hog);
    std::printf("  %-26s %10.3f\n", "pptrack total", ours_ms);
    std::printf("  %-26s %10.3f\n", "PCL GroundBasedPeople...", pcl_ms);
    std::printf("  ratio pptrack / PCL: %.3f\n", ours_ms / pcl_ms);
    std::printf(
        "  people: pptrack %zu (conf > %.2f), PCL %zu (conf > %.2f), same (feet within "
        "%.2f m): %d\n",
        our_feet.size(), min_conf, their_feet.size(), pcl_min_conf, args.match_m, matched);
    for (const auto& p : ours.people)
      std::printf("    pptrack person at (x, z) = (%.2f, %.2f), height %.2f m, confidence %.2f\n",
                  p.foot.x(), p.foot.z(), p.height_m, p.confidence);
    for (const auto& p : theirs)
      std::printf("    PCL     cluster at (x, z) = (%.2f, %.2f), height %.2f m, confidence %.2f\n",
                  p.foot.x(), p.foot.z(), p.height_m, p.confidence);
    const bool same = matched == int(our_feet.size()) && matched == int(their_feet.size());
    std::printf("  same people: %s\n", same ? "yes" : "NO");
  }
  std::printf("peak memory (max RSS): %.1f MB\n", PeakResidentMb());
  return status;
}

}  // namespace

void AddBenchCommand(CLI::App* app, int* exit_code) {
  CLI::App* bench = app->add_subcommand("bench", "Benchmarks (programs that print figures)");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "detect", "pptrack's detector vs PCL's GroundBasedPeopleDetectionApp on the same frames");
  cmd->add_option("clouds", args->clouds,
                  "PCD files (default: five_people.pcd from the data directory)");
  cmd->add_option("--repeats", args->repeats, "repeats per cloud and detector")
      ->capture_default_str();
  cmd->add_option("--match", args->match_m, "feet closer than this are the same person [m]")
      ->capture_default_str();
  AddSettings(cmd, &args->settings, DetectorSections());
  cmd->callback([args, exit_code] { *exit_code = RunBench(*args); });
  AddRenderBench(bench, exit_code);
  AddTrackerBench(bench, exit_code);
  AddScenariosBench(bench, exit_code);
  AddMapBench(bench, exit_code);
  AddFollowBench(bench, exit_code);
  AddSoakBench(bench, exit_code);
  AddClusteringBench(bench, exit_code);
  AddThermalBench(bench, exit_code);
  AddSurveilBench(bench, exit_code);
  AddBagBench(bench, exit_code);
}

}  // namespace pptrack::cli
