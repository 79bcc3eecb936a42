// The one translation unit of pipeline/ that includes OpenCV (drawing, image and video writing).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "pipeline/image_plugin.hpp"
#include "pipeline/report/output.hpp"

namespace pptrack {

namespace {

cv::Mat FrameBgr(const Frame& frame) {
  cv::Mat bgr;
  if (frame.image.empty()) {
    bgr = cv::Mat(frame.intrinsics.height, frame.intrinsics.width, CV_8UC3, cv::Scalar::all(0));
  } else {
    bgr = BgrFromRgb(frame.image);
  }
  return bgr;
}

// The frame with each tracked person's box and id (the target magenta with its joint similarity,
// confirmed green, tentative grey) and the frame's index and stamp.
cv::Mat TrackingBgr(const Frame& frame, const TrackingResult& r) {
  cv::Mat bgr = FrameBgr(frame);
  if (bgr.empty()) return bgr;
  const std::size_t people = r.detection.people.size();
  for (const TrackReport& t : r.tracks.tracks) {
    if (t.detection < 0) continue;  // only what is seen this frame has a box
    const std::size_t d = std::size_t(t.detection);
    const PersonCandidate* p = d < people ? &r.detection.people[d]
                               : d - people < r.detection.partial.size()
                                   ? &r.detection.partial[d - people]
                                   : nullptr;
    if (!p) continue;
    const cv::Scalar color = t.is_target                         ? cv::Scalar(255, 0, 255)
                             : t.state == TrackState::kConfirmed ? cv::Scalar(0, 220, 0)
                                                                 : cv::Scalar(160, 160, 160);
    const cv::Rect box(int(std::lround(p->box.x)), int(std::lround(p->box.y)),
                       int(std::lround(p->box.width)), int(std::lround(p->box.height)));
    cv::rectangle(bgr, box, color, t.is_target ? 3 : 2);
    char label[64];
    if (t.is_target && std::isfinite(t.joint))
      std::snprintf(label, sizeof(label), "target %d  %.2f", t.id, t.joint);
    else
      std::snprintf(label, sizeof(label), "%s%d", t.is_target ? "target " : "", t.id);
    cv::putText(bgr, label, cv::Point(box.x, std::max(14, box.y - 5)), cv::FONT_HERSHEY_SIMPLEX,
                0.55, color, 2, cv::LINE_AA);
  }
  cv::putText(bgr, cv::format("frame %d  t %.2f s", frame.index, frame.stamp_s), {8, 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return bgr;
}

bool WriteImage(const std::string& path, const cv::Mat& bgr, std::string* error) {
  try {
    errno = 0;
    if (!cv::imwrite(path, bgr)) {
      *error = WriteError(path, errno);
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = path + ": cannot write image (" + e.msg + ")";
    return false;
  }
  return true;
}

}  // namespace

bool WriteAnnotatedImage(const std::string& path, const Frame& frame, const DetectionResult& r,
                         std::string* error) {
  cv::Mat bgr = FrameBgr(frame);
  auto draw = [&](const PersonCandidate& p, const cv::Scalar& color) {
    const cv::Rect box(int(std::lround(p.box.x)), int(std::lround(p.box.y)),
                       int(std::lround(p.box.width)), int(std::lround(p.box.height)));
    cv::rectangle(bgr, box, color, 2);
    char label[64];
    if (std::isfinite(p.confidence))
      std::snprintf(label, sizeof(label), "%.2f", p.confidence);
    else
      std::snprintf(label, sizeof(label), "%.2fm", p.height_m);
    cv::putText(bgr, label, cv::Point(box.x, std::max(12, box.y - 4)), cv::FONT_HERSHEY_SIMPLEX,
                0.5, color, 1, cv::LINE_AA);
  };
  for (const auto& p : r.rejected) draw(p, cv::Scalar(0, 0, 255));
  for (const auto& p : r.people) draw(p, cv::Scalar(0, 220, 0));
  for (const auto& p : r.partial) draw(p, cv::Scalar(0, 200, 255));
  return WriteImage(path, bgr, error);
}

bool WriteTrackingImage(const std::string& path, const Frame& frame, const TrackingResult& r,
                        std::string* error) {
  return WriteImage(path, TrackingBgr(frame, r), error);
}

struct TrackVideo::Impl {
  cv::VideoWriter writer;
  cv::Size size;
};

TrackVideo::TrackVideo() : impl_(std::make_unique<Impl>()) {}

TrackVideo::~TrackVideo() {
  if (impl_->writer.isOpened()) impl_->writer.release();  // left under its temporary name
}

std::unique_ptr<TrackVideo> TrackVideo::Create(const std::string& path, double fps,
                                               std::string* error) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".mp4" && ext != ".avi") {
    *error = path + ": a video is written as .mp4 or .avi";
    return nullptr;
  }
  if (!(fps > 0)) {
    *error = path + ": the video needs a frame rate > 0";
    return nullptr;
  }
  auto v = std::unique_ptr<TrackVideo>(new TrackVideo);
  v->path_ = path;
  v->tmp_ = (std::filesystem::path(path).parent_path() /
             (std::filesystem::path(path).stem().string() + ".partial" + ext))
                .string();
  v->fps_ = fps;
  return v;
}

bool TrackVideo::Add(const Frame& frame, const TrackingResult& r, std::string* error) {
  cv::Mat bgr = TrackingBgr(frame, r);
  if (bgr.empty()) return true;
  if (!impl_->writer.isOpened()) {
    const bool mp4 = std::filesystem::path(path_).extension() == ".mp4";
    const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                           : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    impl_->size = bgr.size();
    if (!impl_->writer.open(tmp_, cv::CAP_FFMPEG, fourcc, fps_, impl_->size)) {
      *error = path_ + ": cannot write the video (OpenCV's FFmpeg writer did not open)";
      return false;
    }
  }
  if (bgr.size() != impl_->size) cv::resize(bgr, bgr, impl_->size);
  impl_->writer.write(bgr);
  ++frames_;
  return true;
}

bool TrackVideo::Close(std::string* error) {
  if (!impl_->writer.isOpened()) {
    *error = path_ + ": no frame to write";
    return false;
  }
  impl_->writer.release();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    *error = path_ + ": cannot rename the video (" + ec.message() + ")";
    return false;
  }
  return true;
}

bool WritePlotPanels(const std::string& path, const std::vector<PlotPanel>& panels,
                     std::string* error) {
  const int PW = 560, H = 420, left = 70, right = 20, top = 40, bottom = 55;
  cv::Mat img(H, PW * int(std::max<std::size_t>(1, panels.size())), CV_8UC3, cv::Scalar::all(255));
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const PlotPanel& panel = panels[k];
    const int x0 = int(k) * PW;
    double xmax = 0, ymax = 0;
    for (const auto& s : panel.series)
      for (const auto& [x, y] : s.xy) {
        if (std::isfinite(x)) xmax = std::max(xmax, x);
        if (std::isfinite(y)) ymax = std::max(ymax, y);
      }
    xmax = xmax > 0 ? xmax * 1.05 : 1;
    ymax = ymax > 0 ? ymax * 1.1 : 1;
    auto X = [&](double x) { return x0 + left + int(x / xmax * (PW - left - right)); };
    auto Y = [&](double y) { return H - bottom - int(y / ymax * (H - top - bottom)); };
    for (int g = 0; g <= 5; ++g) {
      const double yv = ymax * g / 5, xv = xmax * g / 5;
      cv::line(img, {X(0), Y(yv)}, {X(xmax), Y(yv)}, cv::Scalar::all(g ? 230 : 120), 1);
      cv::line(img, {X(xv), Y(0)}, {X(xv), Y(ymax)}, cv::Scalar::all(g ? 230 : 120), 1);
      cv::putText(img, cv::format(ymax < 10 ? "%.1f" : "%.0f", yv), {x0 + 8, Y(yv) + 5},
                  cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar::all(60), 1, cv::LINE_AA);
      cv::putText(img, cv::format(xmax < 10 ? "%.1f" : "%.0f", xv), {X(xv) - 14, H - bottom + 18},
                  cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar::all(60), 1, cv::LINE_AA);
    }
    cv::putText(img, panel.title, {x0 + left, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar::all(20), 1, cv::LINE_AA);
    cv::putText(img, panel.x_label, {x0 + left + 120, H - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar::all(40), 1, cv::LINE_AA);
    cv::putText(img, panel.y_label, {x0 + 8, top - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar::all(40), 1, cv::LINE_AA);
    int legend = 0;
    for (const auto& s : panel.series) {
      const cv::Scalar c(s.rgb[2], s.rgb[1], s.rgb[0]);
      auto pts = s.xy;
      std::sort(pts.begin(), pts.end());
      std::vector<cv::Point> line;
      for (const auto& [x, y] : pts) {
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        cv::circle(img, {X(x), Y(y)}, 4, c, cv::FILLED, cv::LINE_AA);
        line.push_back({X(x), Y(y)});
      }
      if (line.size() > 1) cv::polylines(img, line, false, c, 1, cv::LINE_AA);
      cv::circle(img, {x0 + left + 12, top + 12 + 18 * legend}, 4, c, cv::FILLED, cv::LINE_AA);
      cv::putText(img, s.name, {x0 + left + 22, top + 17 + 18 * legend}, cv::FONT_HERSHEY_SIMPLEX,
                  0.45, c, 1, cv::LINE_AA);
      ++legend;
    }
  }
  return WriteImage(path, img, error);
}

bool WriteSimilarityPlot(const std::string& path, const std::vector<SimilaritySample>& samples,
                         std::string* error) {
  const int W = 960, H = 420, left = 60, right = 20, top = 40, bottom = 50;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar::all(255));
  const double t0 = samples.empty() ? 0.0 : samples.front().t;
  const double t1 = samples.empty() ? 1.0 : std::max(samples.back().t, t0 + 1e-3);
  auto X = [&](double t) { return int(left + (t - t0) / (t1 - t0) * (W - left - right)); };
  auto Y = [&](double v) { return int(H - bottom - v * (H - top - bottom)); };
  for (int k = 0; k <= 10; ++k) {  // grid and labels
    const double v = k / 10.0;
    cv::line(img, {left, Y(v)}, {W - right, Y(v)}, cv::Scalar::all(k % 5 ? 235 : 200), 1);
    if (k % 5 == 0)
      cv::putText(img, cv::format("%.1f", v), {10, Y(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  cv::Scalar::all(60), 1, cv::LINE_AA);
  }
  for (int k = 0; k <= 5; ++k) {
    const double t = t0 + k * (t1 - t0) / 5;
    cv::putText(img, cv::format("%.1f s", t), {X(t) - 18, H - bottom + 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar::all(60), 1, cv::LINE_AA);
  }
  struct Curve {
    const char* name;
    float SimilaritySample::*field;
    cv::Scalar color;
  };
  const Curve curves[] = {{"joint (Eq. 19)", &SimilaritySample::joint, {0, 0, 0}},
                          {"motion (Eq. 15)", &SimilaritySample::motion, {200, 80, 0}},
                          {"colour (Eq. 16)", &SimilaritySample::color, {0, 0, 220}},
                          {"HOG (Eq. 18)", &SimilaritySample::hog, {0, 160, 0}}};
  for (int c = 0; c < 4; ++c) {
    std::vector<cv::Point> line;
    for (const auto& s : samples) {
      const float v = s.*(curves[c].field);
      line.push_back({X(s.t), Y(std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f)});
    }
    if (line.size() > 1)
      cv::polylines(img, line, false, curves[c].color, c == 0 ? 2 : 1, cv::LINE_AA);
    cv::line(img, {left + 10 + 190 * c, 20}, {left + 40 + 190 * c, 20}, curves[c].color, 2);
    cv::putText(img, curves[c].name, {left + 46 + 190 * c, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar::all(30), 1, cv::LINE_AA);
  }
  errno = 0;
  try {
    if (cv::imwrite(path, img)) return true;
  } catch (const cv::Exception&) {
  }
  *error = WriteError(path, errno);
  return false;
}

bool WriteMapImage(const std::string& path, const Grid2D& grid,
                   const std::vector<Eigen::Vector2f>& robot,
                   const std::vector<Eigen::Vector2f>& target, const Plan& plan,
                   const std::vector<Eigen::Vector2f>& search, int scale, std::string* error) {
  const GridGeometry& g = grid.geometry;
  if (g.width == 0 || g.height == 0) {
    *error = "the map is empty: nothing to draw in '" + path + "'";
    return false;
  }
  cv::Mat img(g.height * scale, g.width * scale, CV_8UC3);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Cell c = grid.at({x, y});
      const cv::Scalar colour = c == Cell::kOccupied ? cv::Scalar(0, 0, 0)
                                : c == Cell::kFree   ? cv::Scalar(255, 255, 255)
                                                     : cv::Scalar(170, 170, 170);
      const int row = (g.height - 1 - y) * scale;
      img(cv::Rect(x * scale, row, scale, scale)).setTo(colour);
    }
  auto px = [&](const Eigen::Vector2f& p) {
    const Eigen::Vector2f q = (p - g.origin) / g.resolution * float(scale);
    return cv::Point(int(q.x()), int(g.height * scale - q.y()));
  };
  auto polyline = [&](const std::vector<Eigen::Vector2f>& pts, const cv::Scalar& colour) {
    for (std::size_t k = 1; k < pts.size(); ++k)
      cv::line(img, px(pts[k - 1]), px(pts[k]), colour, 1, cv::LINE_AA);
  };
  polyline(plan.points, cv::Scalar(0, 170, 0));
  polyline(target, cv::Scalar(0, 0, 220));
  polyline(robot, cv::Scalar(220, 80, 0));
  for (const auto& p : search) cv::circle(img, px(p), 3, cv::Scalar(0, 140, 255), -1);
  if (!robot.empty()) cv::circle(img, px(robot.back()), 4, cv::Scalar(220, 80, 0), -1);
  if (!target.empty()) cv::circle(img, px(target.back()), 4, cv::Scalar(0, 0, 220), -1);
  if (!cv::imwrite(path, img)) {
    *error = "cannot write '" + path + "'";
    return false;
  }
  return true;
}

}  // namespace pptrack
