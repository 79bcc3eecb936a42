// `pptrack bench scenarios`: the experiment of robot-person-tracking.txt Table 2 on the simulator —
// pptrack's joint likelihood, a motion-only particle filter, and OpenCV's CamShift
// (pipeline/bench/scenario_trial).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include "pipeline/bench/parallel.hpp"
#include "pipeline/bench/scenario_trial.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

struct Args {
  int trials = 30;
  std::string scenarios = "normal,lighting,occlusion,interference,loss";
  bool crowd = true;
  int jobs = DefaultJobs();
};

int Run(const Args& a) {
  std::vector<std::string> names;
  std::stringstream ss(a.scenarios);
  for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  // The crowds have no one target to hold (pptrack's is the first person it confirms): they are
  // in the CLEAR MOT table only.
  std::vector<std::string> table2;
  for (const std::string& n : names)
    if (n.rfind("crowd", 0) != 0) table2.push_back(n);
  if (a.crowd)
    for (const char* n : {"crowd", "crowd?people=12", "crowd?people=20"})
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  for (const std::string& n : names) {  // fail before hours of work, not after
    std::string error, name;
    SimOptions o;
    if (!ParseSimSpec("sim:" + n, &name, &o, &error) || !Simulator::Create(name, o, &error)) {
      std::cerr << "pptrack bench scenarios: " << error << "\n";
      return 2;
    }
  }
  const auto& methods = kTrialMethods;
  std::map<std::string, std::array<int, 3>> wins;
  std::map<std::string, std::array<double, 3>> held_sum;
  std::map<std::string, std::array<std::string, 3>> failed;  // the seeds each method failed
  std::map<std::string, std::array<std::vector<MotMetrics>, 3>> mot;
  const auto start = std::chrono::steady_clock::now();
  // Trials are independent: a pool of `jobs` threads takes them in order.
  std::vector<std::pair<std::string, int>> work;
  for (const std::string& name : names)
    for (int trial = 1; trial <= a.trials; ++trial) work.emplace_back(name, trial);
  std::vector<TrialResult> results(work.size());
  std::size_t done = 0;
  std::mutex print;
  RunInPool(work.size(), a.jobs, [&](std::size_t i) {
    results[i] = RunScenarioTrial(work[i].first, std::uint32_t(work[i].second));
    std::lock_guard<std::mutex> lock(print);
    std::cerr << "\rtrial " << ++done << "/" << work.size() << std::flush;
  });
  for (std::size_t i = 0; i < work.size(); ++i) {
    const TrialResult& r = results[i];
    if (!r.error.empty()) {
      std::cerr << "\npptrack bench scenarios: " << r.error << "\n";
      return 2;
    }
    for (int m = 0; m < 3; ++m) {
      wins[work[i].first][m] += r.ok[m];
      held_sum[work[i].first][m] += r.held[m];
      if (!r.ok[m]) failed[work[i].first][m] += " " + std::to_string(work[i].second);
      mot[work[i].first][m].push_back(r.mot[m]);
    }
  }
  std::cerr << "\n";
  // The paper's Table 2 (successes of 30): ours, particle filter, CamShift; −1 = not reported.
  const std::map<std::string, std::array<int, 3>> paper = {{"normal", {30, 25, 22}},
                                                           {"lighting", {30, 11, -1}},
                                                           {"occlusion", {28, 20, -1}},
                                                           {"interference", {30, 21, 23}},
                                                           {"loss", {26, 19, -1}}};
  std::printf(
      "successful trials of %d (target held >= 95 %% of its visible frames, re-acquired "
      "within 2 s); paper's Table 2 (of 30) in brackets\n",
      a.trials);
  std::printf("  %-14s", "scenario");
  for (const char* m : methods) std::printf(" %30s", m);
  std::printf("\n");
  for (const std::string& name : table2) {
    std::printf("  %-14s", name.c_str());
    for (int m = 0; m < 3; ++m) {
      char cell[64];
      const auto p = paper.count(name) ? paper.at(name)[m] : -1;
      std::snprintf(cell, sizeof(cell), "%d (%s) held %.0f%%", wins[name][m],
                    p < 0 ? "-" : std::to_string(p).c_str(), 100 * held_sum[name][m] / a.trials);
      std::printf(" %30s", cell);
    }
    std::printf("\n");
  }
  for (const std::string& name : table2)
    for (int m = 0; m < 3; ++m)
      if (!failed[name][m].empty())
        std::printf("  %s, %s failed seeds:%s\n", name.c_str(), methods[m],
                    failed[name][m].c_str());
  std::printf(
      "\nCLEAR MOT / IDF1 of everyone, seeds 1-%d summed: MOTA, IDF1, identity switches per 100 "
      "ground-truth tracks (matched within %.1f m on the floor; ground truth under %.0f %% visible "
      "is an ignore region; CamShift follows the target only)\n",
      a.trials, kMatchRadiusM, 100 * kMinVisible);
  std::printf("  %-16s", "scenario");
  for (const char* m : methods) std::printf(" %30s", m);
  std::printf("\n");
  for (const std::string& name : names) {
    std::printf("  %-16s", name.c_str());
    for (int m = 0; m < 3; ++m) {
      const MotMetrics t = CombineMot(mot[name][m]);
      char cell[64];
      std::snprintf(cell, sizeof(cell), "%.3f %.3f %5.1f", t.mota, t.idf1,
                    t.gt_tracks ? 100.0 * t.id_switches / t.gt_tracks : 0.0);
      std::printf(" %30s", cell);
    }
    std::printf("\n");
  }
  std::printf("(%.0f s)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

void AddScenariosBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = bench->add_subcommand(
      "scenarios", "The paper's Table 2 on the simulator: joint likelihood vs baselines");
  cmd->add_option("--trials", args->trials, "seeds per scenario")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scenarios", args->scenarios, "comma-separated")->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "trials run at once (threads)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("!--no-crowd", args->crowd,
                "leave out the crowd with 6, 12 and 20 people (crowd, crowd?people=12, "
                "crowd?people=20), which the scenarios are followed by");
  cmd->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace pptrack::cli
