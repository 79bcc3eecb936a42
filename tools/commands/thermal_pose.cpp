// `pptrack thermal synth-poses | train-poses`: body-pose recognition by Hu moments and the
// Mahalanobis distance (thermal-tracking.txt §3.2, Table 2).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "people/pose.hpp"
#include "pipeline/bench/thermal_eval.hpp"
#include "pipeline/io/image_sequence.hpp"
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
  std::string error;
  if (!WritePoseSet(a.out, poses, a.people, a.reps, a.seed, &written, &error)) {
    std::cerr << "pptrack thermal synth-poses: " << error << "\n";
    return 1;
  }
  std::printf(
      "thermal synth-poses: %d silhouettes (%zu poses x %d people x %d repetitions) in %s\n",
      written, poses.size(), a.people, a.reps, a.out.c_str());
  return 0;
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
  if (!ReadLabelledPoses(a.dir, &labels, &features, &error) ||
      !model.Train(labels, features, &error) ||
      (!a.test.empty() && !ReadLabelledPoses(a.test, &test_labels, &test_features, &error)) ||
      !model.Save(a.model_out, &error)) {
    std::cerr << "pptrack thermal train-poses: " << error << "\n";
    return 1;
  }
  if (a.test.empty()) test_labels = labels, test_features = features;
  // Table 2: the mean distance of each test pose to each model pose; named right / rejected.
  std::printf("thermal train-poses: %zu classes from %zu silhouettes of %s; model %s\n",
              model.classes().size(), labels.size(), a.dir.c_str(), a.model_out.c_str());
  std::printf("mean Mahalanobis distance (Eq. 24) of the %s poses (rows) to the model poses:\n",
              a.test.empty() ? "training" : ("test (" + a.test + ")").c_str());
  std::printf("%-18s", "");
  for (const PoseClass& c : model.classes()) std::printf(" %14s", c.name.c_str());
  std::printf(" %8s %8s %9s\n", "n", "named", "rejected");
  for (const PoseTableRow& row : PoseDistanceTable(model, test_labels, test_features)) {
    std::printf("%-18s", row.label.c_str());
    for (double d : row.mean_distance) std::printf(" %14.1f", d);
    std::printf(" %8d %8d %9d\n", row.n, row.named, row.rejected);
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
