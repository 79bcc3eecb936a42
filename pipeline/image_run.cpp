#include "pipeline/image_run.hpp"

#include <algorithm>

#include "pipeline/stop.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {

ImageRunSummary RunImageBranch(ImageSource& source, ImagePlugin& plugin,
                               const std::vector<ImageSink*>& sinks, std::size_t max_frames) {
  ImageRunSummary s;
  const std::size_t n = max_frames ? std::min(max_frames, source.size()) : source.size();
  const auto fail = [&](ImageRunSummary::Failure f, std::size_t i) {
    s.failure = f;
    s.failed_at = i;
    return s;
  };
  for (std::size_t i = 0; i < n && !(s.stopped = StopRequested()); ++i) {
    ImageFrame frame;
    if (!source.Read(i, &frame, &s.error)) {
      if ((s.stopped = StopRequested())) break;  // a read ended by the stop
      return fail(ImageRunSummary::Failure::kRead, i);
    }
    ImageResult r;
    const auto t0 = std::chrono::steady_clock::now();
    if (!plugin.Process(frame, &r, &s.error)) return fail(ImageRunSummary::Failure::kPlugin, i);
    const double ms = MsSince(t0);
    s.plugin_ms += ms;
    for (ImageSink* sink : sinks)
      if (!sink->Add(i, frame, r, ms, &s.error)) return fail(ImageRunSummary::Failure::kSink, i);
    ++s.frames;
  }
  return s;
}

}  // namespace pptrack
