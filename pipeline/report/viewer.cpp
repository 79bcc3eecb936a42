// `track --view`: the one translation unit that includes PCL's visualization (VTK).
#include "pipeline/report/viewer.hpp"

#include <X11/Xlib.h>  // after VTK: Xlib defines macros (Status, None) that VTK's names collide with
#include <pcl/visualization/pcl_visualizer.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>

#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>

namespace pptrack {

struct LiveViewer::Impl {
  pcl::visualization::PCLVisualizer::Ptr viewer;
  std::map<int, std::deque<Eigen::Vector3f>> paths;  // world positions on the floor, per track
  bool has_cloud = false;
};

LiveViewer::LiveViewer() : impl_(std::make_unique<Impl>()) {}
// Not viewer->close(): PCL 1.13's X interactor then asks the X server for an atom through a
// display it has already let go (a crash at exit); destroying the viewer closes the window.
LiveViewer::~LiveViewer() = default;

std::unique_ptr<LiveViewer> LiveViewer::Create(int width, int height, std::string* error) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    *error =
        "--view needs a display (DISPLAY is not set; on a machine without one run it under "
        "xvfb-run)";
    return nullptr;
  }
  auto v = std::unique_ptr<LiveViewer>(new LiveViewer);
  try {
    v->impl_->viewer = std::make_shared<pcl::visualization::PCLVisualizer>("pptrack track");
  } catch (const std::exception& e) {
    *error = std::string("--view: cannot open the viewer window (") + e.what() + ")";
    return nullptr;
  }
  auto& viewer = *v->impl_->viewer;
  viewer.setSize(width, height);
  viewer.setBackgroundColor(0.08, 0.08, 0.1);
  // From behind the sensor, along its +z, image y down.
  viewer.setCameraPosition(0, -1.2, -3.0, 0, 0, 3, 0, -1, 0);
  viewer.setCameraClipDistances(0.05, 50);
  return v;
}

bool LiveViewer::Show(const Frame& frame, const TrackingResult& r) {
  auto& viewer = *impl_->viewer;
  if (viewer.wasStopped()) return false;
  if (frame.cloud) {
    // Replaced, not updatePointCloud: PCL 1.13's updatePointCloud casts the actor's
    // vtkDataSetMapper to a vtkPolyDataMapper (undefined behaviour, UBSan's vptr check).
    const pcl::visualization::PointCloudColorHandlerRGBAField<PointT> colour(frame.cloud);
    if (impl_->has_cloud) viewer.removePointCloud("cloud");
    viewer.addPointCloud<PointT>(frame.cloud, colour, "cloud");
    viewer.setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, 2,
                                            "cloud");
    impl_->has_cloud = true;
  }
  viewer.removeAllShapes();
  const Eigen::Isometry3f camera_from_world = r.T_world_camera.inverse();
  const std::size_t people = r.detection.people.size();
  for (const TrackReport& t : r.tracks.tracks) {
    const bool confirmed = t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded;
    const Eigen::Vector3f rgb = t.is_target ? Eigen::Vector3f(1, 0, 1)
                                : confirmed ? Eigen::Vector3f(0, 0.86f, 0)
                                            : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    const std::string id = std::to_string(t.id);
    if (confirmed) {  // the recent path on the floor
      auto& path = impl_->paths[t.id];
      path.push_back({t.x[0], t.x[1], 0});
      if (path.size() > 90) path.pop_front();
      for (std::size_t k = 1; k < path.size(); ++k) {
        const Eigen::Vector3f a = camera_from_world * path[k - 1], b = camera_from_world * path[k];
        viewer.addLine(pcl::PointXYZ(a.x(), a.y(), a.z()), pcl::PointXYZ(b.x(), b.y(), b.z()),
                       rgb.x(), rgb.y(), rgb.z(), "path" + id + "_" + std::to_string(k));
      }
    }
    const PersonCandidate* p = nullptr;
    if (t.detection >= 0) {
      const std::size_t d = std::size_t(t.detection);
      p = d < people                                ? &r.detection.people[d]
          : d - people < r.detection.partial.size() ? &r.detection.partial[d - people]
                                                    : nullptr;
    }
    if (!p) {  // tracked but not seen now (occluded, or a moment without its detection): a post
      if (!confirmed) continue;
      const Eigen::Vector3f a = camera_from_world * Eigen::Vector3f(t.x[0], t.x[1], 0);
      const Eigen::Vector3f b = camera_from_world * Eigen::Vector3f(t.x[0], t.x[1], 1.8f);
      viewer.addLine(pcl::PointXYZ(a.x(), a.y(), a.z()), pcl::PointXYZ(b.x(), b.y(), b.z()),
                     rgb.x(), rgb.y(), rgb.z(), "post" + id);
      viewer.addText3D((t.is_target ? "target " : "") + id + " (unseen)",
                       pcl::PointXYZ(b.x(), b.y() - 0.08f, b.z()), 0.08, rgb.x(), rgb.y(), rgb.z(),
                       "label" + id);
      continue;
    }
    // An upright box from the foot to the top, as wide as the person, in the camera frame.
    const float half = std::max(0.15f, 0.5f * p->width_m);
    const float y0 = std::min(p->foot.y(), p->top.y()), y1 = std::max(p->foot.y(), p->top.y());
    const std::string box = "box" + id;
    viewer.addCube(p->centroid.x() - half, p->centroid.x() + half, y0, y1, p->centroid.z() - 0.2f,
                   p->centroid.z() + 0.2f, rgb.x(), rgb.y(), rgb.z(), box);
    viewer.setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_REPRESENTATION,
                                       pcl::visualization::PCL_VISUALIZER_REPRESENTATION_WIREFRAME,
                                       box);
    viewer.setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_LINE_WIDTH, 3, box);
    viewer.setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_COLOR, rgb.x(), rgb.y(),
                                       rgb.z(), box);
    viewer.addText3D((t.is_target ? "target " : "") + id,
                     pcl::PointXYZ(p->centroid.x() - half, y0 - 0.08f, p->centroid.z()), 0.1,
                     rgb.x(), rgb.y(), rgb.z(), "label" + id);
  }
  char status[96];
  std::snprintf(status, sizeof(status), "frame %d  t %.2f s  %zu tracks", frame.index,
                frame.stamp_s, r.tracks.tracks.size());
  viewer.addText(status, 10, 10, 14, 1, 1, 1, "status");
  Render();
  return !viewer.wasStopped();
}

// Not spinOnce: with Debian 12's VTK 9.1, PCL 1.13.0's spinOnce and its interactor's
// ProcessEvents wait in select() for about a second when no X event comes (PCL pull request
// #5542, after 1.13.0) — a second a frame. So: draw, and hand the interactor only the events
// already waiting (mouse, keys, the window being closed).
void LiveViewer::Render() {
  vtkRenderWindow* window = impl_->viewer->getRenderWindow();
  window->Render();
  vtkRenderWindowInteractor* events = window->GetInteractor();
  auto* display = static_cast<Display*>(window->GetGenericDisplayId());
  if (events && display && XPending(display) > 0) events->ProcessEvents();
}

bool LiveViewer::SaveScreenshot(const std::string& path, std::string* error) {
  Render();
  impl_->viewer->saveScreenshot(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *error = path + ": the viewer could not write its screenshot";
    return false;
  }
  return true;
}

}  // namespace pptrack
