// `pptrack bench thermal`: the thermal tracker beside OpenCV's cv::meanShift, cv::CamShift, CSRT
// and KCF on the same frames (S1–S3 and real sequences), error of Eq. (31), IoU >= 0.5 share and
// time per frame on one core.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include "pipeline/bench/thermal_eval.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/sim/thermal_synth.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

struct ThermalBenchArgs {
  int seeds = 4, frames = 120, repeats = 3;
  std::vector<std::string> sequences;  // real ones, beside S1-S3
};

void PrintRows(const std::string& seq, const std::vector<ThermalTrackerFigures>& rows) {
  for (std::size_t c = 0; c < rows.size(); ++c) {
    char ratio[32] = "1";
    if (c > 0)
      std::snprintf(ratio, sizeof(ratio), "%.2f", rows[c].ms_per_frame / rows[0].ms_per_frame);
    std::printf("%-14s %-42s %9.2f %8.3f %11d %9.3f %8s\n", seq.c_str(), rows[c].name.c_str(),
                rows[c].mae_px, rows[c].success, rows[c].far_frames, rows[c].ms_per_frame, ratio);
  }
}

int RunThermalBench(const ThermalBenchArgs& a) {
  if (a.seeds < 1 || a.frames < 2 || a.repeats < 1) {
    std::cerr << "pptrack bench thermal: --seeds >= 1, --frames >= 2, --repeats >= 1\n";
    return 2;
  }
  // The real sequences are opened first: a bad one is named before minutes of synthetic runs.
  std::vector<std::unique_ptr<ImageSequence>> real;
  for (const std::string& dir : a.sequences) {
    std::string error;
    real.push_back(ImageSequence::Open(dir, GreyScaling{}, &error));
    if (real.back() && (real.back()->truth().empty() || real.back()->truth()[0].empty()))
      error = "no ground truth with the target in the first frame", real.back().reset();
    if (!real.back()) {
      std::cerr << "pptrack bench thermal: " << dir << ": " << error << "\n";
      return 1;
    }
  }
  cv::setNumThreads(1);  // CSRT and KCF would use both cores
  std::printf(
      "bench thermal: S1-S3 at 320x240, %d frames, seeds 1-%d, %zu real sequences; %d timing "
      "repeats; one core\n",
      a.frames, a.seeds, a.sequences.size(), a.repeats);
  std::printf("%-14s %-42s %9s %8s %11s %9s %8s\n", "seq", "tracker", "MAE [px]", "success",
              "frames >30", "ms/frame", "vs ours");
  for (ThermalCondition cond :
       {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3}) {
    std::string name;
    const auto rows = CompareThermalTrackers(cond, a.seeds, a.frames, a.repeats, &name);
    PrintRows(name, rows);
  }
  for (std::size_t k = 0; k < real.size(); ++k) {
    std::string error;
    std::vector<ThermalTrackerFigures> rows;
    if (!CompareThermalTrackers(*real[k], a.repeats, &rows, &error)) {
      std::cerr << "pptrack bench thermal: " << a.sequences[k] << ": " << error << "\n";
      return 1;
    }
    PrintRows(std::filesystem::path(a.sequences[k]).lexically_normal().filename().string(), rows);
  }
  std::printf(
      "(MAE: Eq. 31 against the truth, mean over the seeds' frames; success: share of them with "
      "IoU >= 0.5; frames >30: error over 30 px (a third of a synthetic person's height); vs "
      "ours: its time / pptrack multi-feature's; real sequences: started from the first "
      "ground-truth box, each read into memory first)\n");
  return 0;
}

}  // namespace

void AddThermalBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<ThermalBenchArgs>();
  CLI::App* cmd = bench->add_subcommand("thermal",
                                        "The thermal tracker beside OpenCV's (meanShift, CamShift, "
                                        "CSRT, KCF) on S1-S3 and real sequences");
  cmd->add_option("sequences", args->sequences,
                  "real sequences (img/ and groundtruth_rect.txt or VOT groundtruth.txt) to run "
                  "the same trackers on");
  cmd->add_option("--seeds", args->seeds, "sequences per condition")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames per sequence")->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "timing repeats (median)")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunThermalBench(*args); });
}

}  // namespace pptrack::cli
