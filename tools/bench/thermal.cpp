// `pptrack bench thermal`: the thermal tracker beside OpenCV's cv::meanShift and cv::CamShift on
// the same frames (S1–S3), error of Eq. (31) and time per frame on one core.
#include <cstdio>
#include <iostream>
#include <string>

#include "pipeline/bench/thermal_eval.hpp"
#include "pipeline/sim/thermal_synth.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

struct ThermalBenchArgs {
  int seeds = 4, frames = 120, repeats = 3;
};

int RunThermalBench(const ThermalBenchArgs& a) {
  if (a.seeds < 1 || a.frames < 2 || a.repeats < 1) {
    std::cerr << "pptrack bench thermal: --seeds >= 1, --frames >= 2, --repeats >= 1\n";
    return 2;
  }
  std::printf(
      "bench thermal: S1-S3 at 320x240, %d frames, seeds 1-%d, %d timing repeats; one "
      "core\n",
      a.frames, a.seeds, a.repeats);
  std::printf("%-4s %-38s %9s %11s %9s %8s\n", "seq", "tracker", "MAE [px]", "frames >30",
              "ms/frame", "vs ours");
  for (ThermalCondition cond :
       {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3}) {
    std::string name;
    const auto rows = CompareThermalTrackers(cond, a.seeds, a.frames, a.repeats, &name);
    for (std::size_t c = 0; c < rows.size(); ++c) {
      char ratio[32] = "";
      if (c > 0)
        std::snprintf(ratio, sizeof(ratio), "%.2f", rows[c].ms_per_frame / rows[0].ms_per_frame);
      std::printf("%-4s %-38s %9.2f %11d %9.3f %8s\n", name.c_str(), rows[c].name.c_str(),
                  rows[c].mae_px, rows[c].far_frames, rows[c].ms_per_frame, c ? ratio : "1");
    }
  }
  std::printf(
      "(MAE: Eq. 31 against the truth, mean over the seeds' frames; frames >30: error over a"
      " third of the person's height; vs ours: its time / pptrack multi-feature's)\n");
  return 0;
}

}  // namespace

void AddThermalBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<ThermalBenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "thermal", "The thermal mean-shift tracker beside cv::meanShift / cv::CamShift on S1-S3");
  cmd->add_option("--seeds", args->seeds, "sequences per condition")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames per sequence")->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "timing repeats (median)")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunThermalBench(*args); });
}

}  // namespace pptrack::cli
