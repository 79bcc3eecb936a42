// `pptrack thermal synth-poses | train-poses`: body-pose recognition by Hu moments and the
// Mahalanobis distance (thermal-tracking.txt §3.2, Table 2).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "people/pose.hpp"
#include "pipeline/sim/pose_synth.hpp"
#include "tools/cli_common.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

struct PoseArgs {
  std::string dir, test, out, model_out = "poses.yml";
  int people = 5, reps = 5;
  std::uint64_t seed = 1;
  bool arms_down = false;
  double reject = PoseModel().reject_distance;
};

int RunSynthPoses(const PoseArgs& a) {
  if (a.people < 1 || a.people > 5 || a.reps < 1) {
    std::cerr << "pptrack thermal synth-poses: 1 <= --people <= 5, --reps >= 1\n";
    return 2;
  }
  std::vector<BodyPose> poses{BodyPose::kY, BodyPose::kT, BodyPose::kLeftArmRaised};
  if (a.arms_down) poses.push_back(BodyPose::kArmsDown);
  int written = 0;
  for (BodyPose pose : poses) {
    const fs::path dir = fs::path(a.out) / PoseName(pose);
    std::error_code ec;
    fs::create_directories(dir, ec);
    for (int p = 0; p < a.people; ++p)
      for (int r = 0; r < a.reps; ++r) {
        char name[40];
        std::snprintf(name, sizeof(name), "person%d_rep%02d.png", p + 1, r + 1);
        const PoseFrame f = RenderPose(pose, p, a.seed * 1000 + std::uint64_t(r));
        if (!cv::imwrite((dir / name).string(), f.grey)) {
          std::cerr << "pptrack thermal synth-poses: " << dir.string() << ": cannot write\n";
          return 1;
        }
        ++written;
      }
  }
  std::printf(
      "thermal synth-poses: %d silhouettes (%zu poses x %d people x %d repetitions) in %s\n",
      written, poses.size(), a.people, a.reps, a.out.c_str());
  return 0;
}

// The images of each labelled sub-folder of `dir` (label = the folder's name), as features.
bool ReadLabelled(const std::string& dir, std::vector<std::string>* labels,
                  std::vector<HuFeature>* features, std::string* error) {
  if (!fs::is_directory(dir)) {
    *error = dir + ": not a directory (one sub-folder of silhouette images per pose)";
    return false;
  }
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(folder)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp")
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const cv::Mat grey = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
      if (grey.empty()) {
        *error = f.string() + ": not a readable image";
        return false;
      }
      HuFeature h;
      if (!ComputeHuFeature(ExtractSilhouette(grey), &h)) {
        *error = f.string() + ": no silhouette found (no warm region against the background)";
        return false;
      }
      labels->push_back(folder.filename().string());
      features->push_back(h);
    }
  }
  if (labels->empty()) {
    *error = dir + ": no labelled images (expected DIR/<pose>/*.png)";
    return false;
  }
  return true;
}

int RunTrainPoses(const PoseArgs& a) {
  std::string error;
  if (!(a.reject > 0)) {
    std::cerr << "pptrack thermal train-poses: --reject must be > 0\n";
    return 2;
  }
  std::vector<std::string> labels, test_labels;
  std::vector<HuFeature> features, test_features;
  PoseModel model;
  model.reject_distance = a.reject;
  if (!ReadLabelled(a.dir, &labels, &features, &error) || !model.Train(labels, features, &error) ||
      (!a.test.empty() && !ReadLabelled(a.test, &test_labels, &test_features, &error)) ||
      !model.Save(a.model_out, &error)) {
    std::cerr << "pptrack thermal train-poses: " << error << "\n";
    return 1;
  }
  if (a.test.empty()) test_labels = labels, test_features = features;
  // Table 2: the mean distance of each test pose to each model pose; named right / rejected.
  std::vector<std::string> rows;
  for (const std::string& l : test_labels)
    if (std::find(rows.begin(), rows.end(), l) == rows.end()) rows.push_back(l);
  std::printf("thermal train-poses: %zu classes from %zu silhouettes of %s; model %s\n",
              model.classes().size(), labels.size(), a.dir.c_str(), a.model_out.c_str());
  std::printf("mean Mahalanobis distance (Eq. 24) of the %s poses (rows) to the model poses:\n",
              a.test.empty() ? "training" : ("test (" + a.test + ")").c_str());
  std::printf("%-18s", "");
  for (const PoseClass& c : model.classes()) std::printf(" %14s", c.name.c_str());
  std::printf(" %8s %8s %9s\n", "n", "named", "rejected");
  for (const std::string& row : rows) {
    std::vector<double> mean(model.classes().size(), 0);
    int n = 0, right = 0, rejected = 0;
    for (std::size_t i = 0; i < test_labels.size(); ++i) {
      if (test_labels[i] != row) continue;
      const PoseMatch m = model.Classify(test_features[i]);
      for (std::size_t c = 0; c < mean.size(); ++c) mean[c] += m.distances[c];
      ++n, right += m.name == row, rejected += m.name.empty();
    }
    std::printf("%-18s", row.c_str());
    for (double d : mean) std::printf(" %14.1f", d / n);
    std::printf(" %8d %8d %9d\n", n, right, rejected);
  }
  std::printf("(reject above %.1f; a row whose pose the model lacks should be all rejected)\n",
              model.reject_distance);
  return 0;
}

}  // namespace

void AddThermalPoseCommands(CLI::App* thermal, int* exit_code) {
  auto args = std::make_shared<PoseArgs>();
  CLI::App* synth = thermal->add_subcommand(
      "synth-poses", "Write labelled thermal silhouettes: Y, T, left arm raised (Fig. 9)");
  synth->add_option("--out", args->out, "directory (<pose>/personP_repRR.png)")->required();
  synth->add_option("--people", args->people, "builds, 1-5")->capture_default_str();
  synth->add_option("--reps", args->reps, "repetitions per person")->capture_default_str();
  synth->add_option("--seed", args->seed, "another seed: other repetitions")->capture_default_str();
  synth->add_flag("--arms-down", args->arms_down, "also people showing no pose (arms_down/)");
  synth->callback([args, exit_code] { *exit_code = RunSynthPoses(*args); });

  CLI::App* train = thermal->add_subcommand(
      "train-poses", "Learn pose classes (Hu moments, Mahalanobis) from DIR/<pose>/ images");
  train->add_option("dir", args->dir, "one sub-folder of silhouette images per pose")->required();
  train->add_option("--test", args->test, "held-out DIR/<pose>/ images for the distance table");
  train->add_option("--out", args->model_out, "the model (YAML or JSON)")->capture_default_str();
  train->add_option("--reject", args->reject, "reject above this distance")->capture_default_str();
  train->callback([args, exit_code] { *exit_code = RunTrainPoses(*args); });
}

}  // namespace pptrack::cli
