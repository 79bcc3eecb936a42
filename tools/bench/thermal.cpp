// `pptrack bench thermal`: the thermal tracker beside OpenCV's cv::meanShift and cv::CamShift on
// the same frames (S1–S3), error of Eq. (31) and time per frame on one core.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "people/mean_shift.hpp"
#include "pipeline/sim/thermal_synth.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

struct ThermalBenchArgs {
  int seeds = 4, frames = 120, repeats = 3;
};

struct Candidate {
  std::string name;
  // Makes a fresh tracker: init(first frame, box) then track(frame) → box.
  std::function<std::function<ImageBox(const cv::Mat&)>(const cv::Mat&, const ImageBox&)> make;
};

std::vector<Candidate> Candidates() {
  std::vector<Candidate> c;
  for (bool edges : {true, false}) {
    c.push_back({std::string("pptrack mean shift, ") + (edges ? "multi-feature" : "single-feature"),
                 [edges](const cv::Mat& g, const ImageBox& b) {
                   MeanShiftConfig cfg;
                   cfg.edge_feature = edges;
                   auto t = std::make_shared<MeanShiftTracker>(cfg);
                   std::string e;
                   t->Init(g, b, &e);
                   return std::function<ImageBox(const cv::Mat&)>(
                       [t](const cv::Mat& f) { return t->Track(f).box; });
                 }});
  }
  for (auto method :
       {OpenCvHistogramTracker::Method::kMeanShift, OpenCvHistogramTracker::Method::kCamShift})
    for (bool edges : {true, false}) {
      const std::string name =
          std::string(method == OpenCvHistogramTracker::Method::kMeanShift ? "cv::meanShift, "
                                                                           : "cv::CamShift, ") +
          (edges ? "multi-feature" : "single-feature");
      c.push_back({name, [edges, method](const cv::Mat& g, const ImageBox& b) {
                     MeanShiftConfig cfg;
                     cfg.edge_feature = edges;
                     auto t = std::make_shared<OpenCvHistogramTracker>(cfg, method);
                     std::string e;
                     t->Init(g, b, &e);
                     return std::function<ImageBox(const cv::Mat&)>(
                         [t](const cv::Mat& f) { return t->Track(f); });
                   }});
    }
  return c;
}

int RunThermalBench(const ThermalBenchArgs& a) {
  if (a.seeds < 1 || a.frames < 2 || a.repeats < 1) {
    std::cerr << "pptrack bench thermal: --seeds >= 1, --frames >= 2, --repeats >= 1\n";
    return 2;
  }
  const std::vector<Candidate> candidates = Candidates();
  std::printf(
      "bench thermal: S1-S3 at 320x240, %d frames, seeds 1-%d, %d timing repeats; one "
      "core\n",
      a.frames, a.seeds, a.repeats);
  std::printf("%-4s %-38s %9s %11s %9s %8s\n", "seq", "tracker", "MAE [px]", "frames >30",
              "ms/frame", "vs ours");
  for (ThermalCondition cond :
       {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3}) {
    std::vector<ThermalSequence> seqs;
    for (int seed = 1; seed <= a.seeds; ++seed)
      seqs.push_back(MakeThermalSequence(cond, std::uint64_t(seed), a.frames));
    std::vector<double> ms(candidates.size());
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      double mae = 0;
      int far = 0;
      std::vector<double> times;  // per repeat: ms per frame over all seeds
      for (int rep = 0; rep < a.repeats; ++rep) {
        double total_ms = 0;
        int n = 0;
        for (const ThermalSequence& s : seqs) {
          auto track = candidates[c].make(s.frames[0], s.truth[0]);
          for (std::size_t k = 1; k < s.frames.size(); ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            const ImageBox b = track(s.frames[k]);
            total_ms += MsSince(t0);
            ++n;
            if (rep == 0) {
              const double e = BoxError(s.truth[k], b);
              mae += e;
              far += e > 30;
            }
          }
        }
        times.push_back(total_ms / n);
      }
      ms[c] = Median(times);
      const double frames = double(seqs.size() * (seqs[0].frames.size() - 1));
      char ratio[32] = "";
      if (c > 0) std::snprintf(ratio, sizeof(ratio), "%.2f", ms[c] / ms[0]);
      std::printf("%-4s %-38s %9.2f %11d %9.3f %8s\n", seqs[0].name.c_str(),
                  candidates[c].name.c_str(), mae / frames, far, ms[c], c ? ratio : "1");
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
