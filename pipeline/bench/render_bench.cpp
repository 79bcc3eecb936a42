#include "pipeline/bench/render_bench.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "pipeline/sim/simulator.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {

bool MeasureRendering(const std::string& scenario, int frames, const std::string& real,
                      RenderFigures* figures, std::string* error) {
  SimOptions options;
  options.frames = frames;
  options.real_people = real;
  auto sim = Simulator::Create(scenario, options, error);
  if (!sim) return false;
  std::vector<double> ms;
  std::vector<int> in_view;
  Frame frame;
  std::vector<GroundTruth> truth;
  while (true) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!sim->Next(&frame, &truth)) break;
    ms.push_back(MsSince(t0));
    in_view.push_back(int(
        std::count_if(truth.begin(), truth.end(), [](const GroundTruth& g) { return g.has_box; })));
  }
  figures->frames = ms.size();
  figures->people = sim->scenario().people.size();
  if (ms.empty()) return true;
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  figures->median_in_view = double(*std::next(in_view.begin(), std::ptrdiff_t(in_view.size() / 2)));
  figures->median_ms = sorted[sorted.size() / 2];
  figures->min_ms = sorted.front();
  figures->max_ms = sorted.back();
  return true;
}

}  // namespace pptrack
