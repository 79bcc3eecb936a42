// `pptrack bench clustering` (issue 9): every stage's time, the points in and out of each, and the
// people found, on recorded clouds and on simulator crowds of 1–30 people at three resolutions,
// with PCL's GroundBasedPeopleDetectionApp on the same frames in the same run; a table, a CSV and
// a plot of time per frame against points and against people; `--sweep` for tuning. The
// measurement is pipeline/bench/clustering_measure.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mapping/navigation.hpp"
#include "pipeline/bench/clustering_measure.hpp"
#include "pipeline/files.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct ClusteringArgs {
  std::vector<std::string> inputs;  // PCD files or directories
  std::string crowds = "1,5,10,20,30";
  std::string sizes = "320x240,640x480,1280x960";
  int frame = 30;     // the simulator frame measured (people walked into place)
  std::string sweep;  // name=v1,v2,...
  std::string out = "out/bench_clustering";
  bool pcl = true;
  ClusteringMeasureOptions measure;
  Settings settings;  // the detector's sections
};

std::vector<int> ParseInts(const std::string& text, std::string* error, const char* what) {
  std::vector<int> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      const int n = std::stoi(item, &used);
      if (used != item.size() || n < 1) throw std::invalid_argument(item);
      v.push_back(n);
    } catch (const std::exception&) {
      *error = std::string(what) + ": '" + item + "' is not a whole number >= 1";
      return {};
    }
  }
  return v;
}

/// `--sweep name=v1,v2`: the settings of each run (any setting of the detector's sections).
bool SweepSettings(const ClusteringArgs& a, std::vector<std::pair<std::string, Settings>>* settings,
                   std::string* error) {
  if (a.sweep.empty()) {
    settings->push_back({"default", a.settings});
    return true;
  }
  const auto eq = a.sweep.find('=');
  const std::string name = a.sweep.substr(0, eq);
  const SettingField* field = FindSetting(name);
  const auto& sections = DetectorSections();
  if (!field || field->flag ||
      std::find(sections.begin(), sections.end(), field->section) == sections.end()) {
    *error = "--sweep: cannot sweep '" + name +
             "' (a detector setting with a value: voxel, cluster-tolerance, min-confidence, "
             "heads-min-distance, min-height, max-depth, ...)";
    return false;
  }
  std::stringstream ss(eq == std::string::npos ? "" : a.sweep.substr(eq + 1));
  for (std::string item; std::getline(ss, item, ',');) {
    Settings o = a.settings;
    std::string why;
    if (item.empty() || !field->set(o, item, &why)) {
      *error = "--sweep: '" + item + "' is not a value of " + name +
               (why.empty() ? std::string() : " (" + why + ")");
      return false;
    }
    settings->push_back({name + "=" + item, o});
  }
  if (settings->empty()) {
    *error = "--sweep: expected name=v1,v2,..., got '" + a.sweep + "'";
    return false;
  }
  return true;
}

int RunClusteringBench(ClusteringArgs a) {
  if (a.measure.repeats < 1 || a.frame < 0) {
    std::cerr << "pptrack bench clustering: need --repeats >= 1 and --frame >= 0\n";
    return 2;
  }
  const std::string data = DataDir();
  Settings& opt = a.settings;
  std::string& svm = opt.tracking.detection.hog.svm_path;
  if (svm.empty() && opt.classifier != "opencv" && opt.classifier != "pptrack" &&
      opt.classifier != "none")
    svm = data + "/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  std::string error;
  std::vector<std::pair<std::string, Settings>> settings;
  if (!SweepSettings(a, &settings, &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    return 2;
  }
  ClusteringInputSpec spec;
  spec.paths = a.inputs;
  spec.sim_frame = a.frame;
  if (!a.crowds.empty() && !a.sizes.empty()) {
    spec.crowds = ParseInts(a.crowds, &error, "--crowds");
    if (spec.crowds.empty()) {
      std::cerr << "pptrack bench clustering: " << error << "\n";
      return 1;
    }
    std::stringstream ss(a.sizes);
    for (std::string size; std::getline(ss, size, ',');) spec.sizes.push_back(size);
  }
  std::vector<ClusteringInput> inputs;
  if (!LoadClusteringInputs(spec, &inputs, &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    return 1;
  }
  if (inputs.empty()) {
    std::cerr << "pptrack bench clustering: no input (give PCD files or keep --crowds)\n";
    return 2;
  }
  std::string lock_error;
  const auto lock = OutputLock::Acquire(a.out, &lock_error);  // makes the folder; one run in it
  if (!lock) {
    std::cerr << "pptrack bench clustering: " << lock_error << "\n";
    return 1;
  }
  RecordFile csv;  // a row at a time
  if (!csv.Open((fs::path(a.out) / "clustering.csv").string(), &error) ||
      !csv.Write(ClusteringCsvHeader(), &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    return 1;
  }
  std::printf(
      "bench clustering: %zu inputs x %zu setting(s), %d repeats each, medians [ms], one "
      "core; HOG: %s; PCL's app on the same frames with the same settings and ground "
      "plane%s\n",
      inputs.size(), settings.size(), a.measure.repeats,
      opt.classifier == "opencv"    ? "OpenCV's people detector"
      : opt.classifier == "pptrack" ? "pptrack's HOG with OpenCV's SVM"
      : svm.empty()                 ? "none"
                                    : "PCL's SVM (as PCL's app)",
      a.pcl ? "" : " (off: --no-pcl)");
  std::printf("%s", ClusteringTableHeader().c_str());
  std::vector<ClusteringRow> rows;
  int status = 0;
  const std::string default_svm = data + "/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  for (const auto& [setting, o] : settings) {
    for (const ClusteringInput& in : inputs) {
      ClusteringRow row;
      const CameraIntrinsics& k = in.frame.intrinsics;
      Settings oi = o;  // the frame's own camera
      char text[128];
      std::snprintf(text, sizeof(text), "%g,%g,%g,%g", k.fx, k.fy, k.cx, k.cy);
      TrackingConfig resolved;
      if (!FindSetting("intrinsics")->set(oi, text, &error) || !oi.Resolve(&resolved, &error)) {
        std::cerr << "pptrack bench clustering: " << error << "\n";
        return 1;
      }
      const PipelineConfig& config = resolved.detection;
      std::unique_ptr<PclReferenceDetector> reference;
      if (a.pcl) {
        reference =
            PclReferenceDetector::Create(ReferenceConfigFor(config, k, default_svm), &error);
        if (!reference) {
          std::cerr << "pptrack bench clustering: " << error << " (--no-pcl runs without it)\n";
          return 1;
        }
      }
      if (!MeasureClustering(in, config, setting, reference.get(), a.measure, &row, &error)) {
        std::cerr << "pptrack bench clustering: " << error << "\n";
        status = 1;
        continue;
      }
      std::printf("%s", ClusteringTableRow(row).c_str());
      std::fflush(stdout);
      if (!csv.Write(ClusteringCsvRow(row), &error)) {
        std::cerr << "pptrack bench clustering: " << error << "\n";
        return 1;
      }
      rows.push_back(row);
    }
  }
  std::printf(
      "(people: visible / simulated; P/R: precision / recall of the detections against "
      "the people at least %.0f %% visible, within %.2f m on the floor; both: feet "
      "within %.2f m; det: pptrack's detection with building the colour image, as PCL's app "
      "does; ratio: det / PCL; trk: the tracker's update with this frame's detections; map: "
      "OctoMap's insertPointCloud of the voxel cloud (a fresh tree), which track --map does "
      "every %dth frame; spread: pptrack's insertion of it, the same cells, spread over the "
      "frames until the next as track does, all parts summed, and /map its ratio to OctoMap's; "
      "part: the longest of those parts; frame: det + trk + part, the worst frame of one "
      "core)\n",
      100 * a.measure.min_visible, a.measure.truth_m, a.measure.match_m,
      NavigationConfig{}.map_every);
  const std::string png = (fs::path(a.out) / "clustering.png").string();
  if (!csv.Close(&error) || !WriteClusteringPlot(rows, png, &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    status = 1;
  }
  std::printf("bench clustering: %s/clustering.csv, %s\n", a.out.c_str(), png.c_str());
  return status;
}

}  // namespace

void AddClusteringBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<ClusteringArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "clustering",
      "Every stage's time, points and people on PCD files and simulator crowds, beside PCL's app");
  cmd->add_option("inputs", args->inputs, "PCD files or directories of them");
  cmd->add_option("--crowds", args->crowds,
                  "simulator crowds: people per scene, comma-separated; empty: none")
      ->capture_default_str();
  cmd->add_option("--sizes", args->sizes, "simulator resolutions WxH, comma-separated")
      ->capture_default_str();
  cmd->add_option("--frame", args->frame, "the simulator frame measured")->capture_default_str();
  cmd->add_option("--repeats", args->measure.repeats, "runs per input (medians)")
      ->capture_default_str();
  cmd->add_option("--match", args->measure.match_m, "both detectors found it: feet this close [m]")
      ->capture_default_str();
  cmd->add_option("--truth-match", args->measure.truth_m,
                  "a detection this close to a visible simulated person is a true one [m]")
      ->capture_default_str();
  cmd->add_option("--min-visible", args->measure.min_visible,
                  "simulated people count from this visible fraction")
      ->capture_default_str();
  cmd->add_option("--sweep", args->sweep,
                  "name=v1,v2,...: one run per value of a detector setting (voxel, "
                  "cluster-tolerance, min-confidence, heads-min-distance, min-height, ...)");
  cmd->add_option("--out", args->out, "directory of clustering.csv and clustering.png")
      ->capture_default_str();
  cmd->add_flag("!--no-pcl", args->pcl, "without PCL's app");
  AddSettings(cmd, &args->settings, DetectorSections());
  cmd->callback([args, exit_code] { *exit_code = RunClusteringBench(*args); });
}

}  // namespace pptrack::cli
