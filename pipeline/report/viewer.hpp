#pragma once
#include <memory>
#include <string>

#include "pipeline/frame.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/run.hpp"

namespace pptrack {

/// @brief `track --view`: a live PCLVisualizer window (VTK) with the frame's cloud in its own
/// colours, a box around each tracked person seen in it (the target magenta, confirmed green,
/// tentative grey) with its id, and the tracks' recent paths on the floor. The camera looks along
/// the sensor's +z (y down). The only code that includes pcl/visualization.
class LiveViewer {
 public:
  /// @brief nullptr + *error when there is no display (DISPLAY unset) or VTK cannot open one.
  static std::unique_ptr<LiveViewer> Create(int width, int height, std::string* error);
  ~LiveViewer();
  /// @brief Draws the frame and lets the window handle its events. False once the user has
  /// closed the window.
  bool Show(const Frame& frame, const TrackingResult& result);
  /// @brief Writes what the window shows now as a PNG; false + *error when it cannot.
  bool SaveScreenshot(const std::string& path, std::string* error);

 private:
  struct Impl;
  LiveViewer();
  void Render();
  std::unique_ptr<Impl> impl_;
};

/// @brief The window as a sink of a run: each frame shown; closing the window ends the run.
class ViewerSink final : public RunSink {
 public:
  explicit ViewerSink(LiveViewer& viewer) : viewer_(viewer) {}
  bool Add(const RunFrame& f, std::string*) override {
    closed_ = closed_ || !viewer_.Show(*f.frame, *f.result);
    return true;
  }
  bool StopRequested() const override { return closed_; }
  bool closed() const { return closed_; }

 private:
  LiveViewer& viewer_;
  bool closed_ = false;
};

}  // namespace pptrack
