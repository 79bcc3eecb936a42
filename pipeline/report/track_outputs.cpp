#include "pipeline/report/track_outputs.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mapping/navigation.hpp"
#include "pipeline/report/mot_io.hpp"
#include "pipeline/report/output.hpp"
#include "pipeline/thinned_series.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json CommandJson(const NavigationStep& s) {
  return {{"t", s.command.t},
          {"v", s.command.v},
          {"w", s.command.w},
          {"mode", ToString(s.command.mode)},
          {"reason", s.command.reason},
          {"robot", {s.robot.position.x(), s.robot.position.y(), s.robot.yaw}},
          {"plan_steps", s.plan.reachable ? s.plan.steps : -1},
          {"map_updated", s.map_updated},
          {"map_ms", s.map_ms},
          {"grid_ms", s.grid_ms}};
}

/// Wall time of one frame's stages [ms]: detection's own (StageTimes), the tracker's (what
/// PeopleTracking::Process spent beyond detection) and the map's (insertion + floor grid).
nlohmann::json TimesJson(const StageTimes& d, double process_ms, std::optional<double> map_ms) {
  nlohmann::json j = {{"voxel", d.voxel_ms},
                      {"ground", d.ground_ms},
                      {"cluster", d.cluster_ms},
                      {"subcluster", d.subcluster_ms},
                      {"hog", d.hog_ms},
                      {"detection", d.total_ms},
                      {"tracking", std::max(0.0, process_ms - d.total_ms)},
                      {"total", process_ms + map_ms.value_or(0.0)}};
  if (map_ms) j["map"] = *map_ms;  // a --map run
  return j;
}

nlohmann::json FrameJson(int index, const TrackingResult& r) {
  const TrackerFrame& f = r.tracks;
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& t : f.tracks) {
    std::vector<double> cov(t.covariance.data(), t.covariance.data() + 16);
    tracks.push_back({{"id", t.id},
                      {"state", ToString(t.state)},
                      {"is_target", t.is_target},
                      {"x", t.x[0]},
                      {"y", t.x[1]},
                      {"vx", t.x[2]},
                      {"vy", t.x[3]},
                      {"covariance", cov},
                      {"detection", t.detection},
                      {"rho_motion", Num(t.rho_motion)},
                      {"rho_color", Num(t.rho_color)},
                      {"rho_hog", Num(t.rho_hog)},
                      {"joint", Num(t.joint)},
                      {"unseen_s", t.unseen_s},
                      {"reported", t.reported}});
  }
  nlohmann::json search = nlohmann::json::array();
  for (const auto& p : f.search_points) search.push_back({p.x(), p.y()});
  nlohmann::json j = {{"frame", index},        {"t", f.t},
                      {"target", f.target_id}, {"target_lost", f.target_lost},
                      {"alert", f.alert},      {"search_points", search},
                      {"tracks", tracks},      {"detections", r.inputs.size()}};
  if (!r.detection.ok) j["error"] = r.detection.error;
  return j;
}

class TracksJsonl final : public RunSink {
 public:
  bool Open(const std::string& path, std::string* error) { return file_.Open(path, error); }
  bool Add(const RunFrame& f, std::string* error) override {
    nlohmann::json line = FrameJson(f.frame->index, *f.result);
    std::optional<double> map_ms;
    if (f.navigation) map_ms = f.navigation->map_ms + f.navigation->grid_ms;
    line["ms"] = TimesJson(f.result->detection.times, f.process_ms, map_ms);
    if (f.latency_ms) {
      line["latency_ms"] = *f.latency_ms;
      line["dropped"] = f.dropped;
    }
    return file_.Write(line.dump() + "\n", error);
  }
  bool Failed(int sequence, const std::string& why, std::string* error) override {
    return file_.Write(nlohmann::json{{"frame", sequence}, {"error", why}}.dump() + "\n", error);
  }
  bool Finish(const RunSummary&, std::string* error) override { return file_.Close(error); }
  std::string Written() const override { return file_.failed() ? "" : "tracks.jsonl"; }

 private:
  RecordFile file_;
};

class MotCsv final : public RunSink {
 public:
  bool Open(const std::string& path, std::string* error) {
    return file_.Open(path, error) && file_.Write("frame,id,x,y,is_target\n", error);
  }
  bool Add(const RunFrame& f, std::string* error) override {
    std::string rows;
    for (const auto& t : f.result->tracks.tracks) {
      if (!t.reported) continue;
      char row[128];
      std::snprintf(row, sizeof(row), "%d,%d,%.4f,%.4f,%d\n", f.frame->index, t.id, t.x[0], t.x[1],
                    int(t.is_target));
      rows += row;
    }
    return file_.Write(rows, error);  // a frame at a time: a killed run keeps every one
  }
  bool Finish(const RunSummary&, std::string* error) override { return file_.Close(error); }
  std::string Written() const override { return file_.failed() ? "" : "tracks_mot.csv"; }

 private:
  RecordFile file_;
};

class GroundTruthCsv final : public RunSink {
 public:
  explicit GroundTruthCsv(std::string path) : path_(std::move(path)) {}
  bool Add(const RunFrame& f, std::string* error) override {
    if (!f.truth) return true;
    std::string rows;
    if (!file_.is_open()) {
      if (file_.failed() || !file_.Open(path_, error)) return false;
      rows = GroundTruthCsvHeader() + "\n";
    }
    for (const auto& g : *f.truth) rows += GroundTruthCsvRow(g) + "\n";
    return file_.Write(rows, error);
  }
  bool Finish(const RunSummary&, std::string* error) override {
    return !file_.is_open() || (written_ = file_.Close(error));
  }
  std::string Written() const override { return written_ ? "gt.csv" : ""; }

 private:
  std::string path_;
  RecordFile file_;
  bool written_ = false;
};

class CommandsJsonl final : public RunSink {
 public:
  bool Open(const std::string& path, std::string* error) { return file_.Open(path, error); }
  bool Add(const RunFrame& f, std::string* error) override {
    if (!f.navigation) return true;
    return file_.Write(CommandJson(*f.navigation).dump() + "\n", error);
  }
  bool Finish(const RunSummary&, std::string* error) override { return file_.Close(error); }
  std::string Written() const override { return file_.failed() ? "" : "commands.jsonl"; }

 private:
  RecordFile file_;
};

class SimilarityPlot final : public RunSink {
 public:
  explicit SimilarityPlot(std::string path) : path_(std::move(path)) {}
  bool Add(const RunFrame& f, std::string*) override {
    SimilaritySample s;
    s.t = f.frame->stamp_s;
    for (const auto& t : f.result->tracks.tracks)
      if (t.is_target && t.detection >= 0)
        s = {f.frame->stamp_s, t.joint, t.rho_motion, t.rho_color, t.rho_hog};
    samples_.Add(s);  // zero while the target took no detection (lost, hidden)
    return true;
  }
  bool Finish(const RunSummary&, std::string* error) override {
    written_ = WriteAtomically(
        path_,
        [&](const std::string& tmp, std::string* e) {
          return WriteSimilarityPlot(tmp, samples_.items(), e);
        },
        error);
    return written_;
  }
  std::string Written() const override { return written_ ? "similarity.png" : ""; }

 private:
  std::string path_;
  ThinnedSeries<SimilaritySample> samples_;  // bounded over a run of any length
  bool written_ = false;
};

class MapFiles final : public RunSink {
 public:
  MapFiles(const std::string& dir, Navigator& navigator) : dir_(dir), navigator_(navigator) {}
  bool Add(const RunFrame& f, std::string*) override {
    if (!f.result->tracks.search_points.empty()) last_search_ = f.result->tracks.search_points;
    return true;
  }
  bool Finish(const RunSummary&, std::string* error) override {
    const fs::path bt = dir_ / "map.bt", png = dir_ / "map.png";
    Navigator& nav = navigator_;  // Floor() projects the grid when the map changed
    written_ = WriteAtomically(
                   bt.string(),
                   [&](const std::string& tmp, std::string* e) { return nav.map().Save(tmp, e); },
                   error) &&
               WriteAtomically(
                   png.string(),
                   [&](const std::string& tmp, std::string* e) {
                     return WriteMapImage(tmp, nav.Floor(), nav.robot_path(), nav.target_path(),
                                          nav.plan(), last_search_, 3, e);
                   },
                   error);
    return written_;
  }
  std::string Written() const override { return written_ ? "map.bt, map.png" : ""; }

 private:
  fs::path dir_;
  Navigator& navigator_;
  std::vector<Eigen::Vector2f> last_search_;
  bool written_ = false;
};

/// Every `every_`-th frame is kept in DIR/frames/; when more than `max` are kept, every second
/// one is deleted and the spacing doubles.
class Snapshots final : public RunSink {
 public:
  Snapshots(const fs::path& dir, int max) : dir_(dir / "frames"), max_(max) {
    std::error_code ec;
    if (fs::is_directory(dir_, ec))  // a previous run's frames would mix with this run's
      for (const auto& e : fs::directory_iterator(dir_, ec))
        if (e.path().filename().string().rfind("frame_", 0) == 0) fs::remove(e.path(), ec);
    if (max_ > 0) fs::create_directories(dir_, ec);
  }
  bool Add(const RunFrame& f, std::string* error) override {
    const Frame& frame = *f.frame;
    if (max_ <= 0 || frame.index % every_ != 0) return true;
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.jpg", frame.index);
    if (!WriteTrackingImage((dir_ / name).string(), frame, *f.result, error)) {
      failed_ = true;
      return false;
    }
    kept_.push_back({frame.index, dir_ / name});
    if (int(kept_.size()) > max_) {
      every_ *= 2;
      std::vector<std::pair<int, fs::path>> left;
      std::error_code ec;
      for (auto& k : kept_)
        if (k.first % every_ == 0)
          left.push_back(k);
        else
          fs::remove(k.second, ec);
      kept_ = std::move(left);
    }
    return true;
  }
  std::string Written() const override { return max_ > 0 && !failed_ ? "frames/" : ""; }

 private:
  fs::path dir_;
  int max_;
  bool failed_ = false;
  int every_ = 15;
  std::vector<std::pair<int, fs::path>> kept_;
};

class Video final : public RunSink {
 public:
  Video(std::unique_ptr<TrackVideo> video, std::string path)
      : video_(std::move(video)), path_(std::move(path)) {}
  bool Add(const RunFrame& f, std::string* error) override {
    if (!video_ || video_->Add(*f.frame, *f.result, error)) return true;
    video_.reset();  // the run goes on without it
    return false;
  }
  bool Finish(const RunSummary&, std::string* error) override {
    if (!video_) return true;
    closed_ = video_->Close(error);
    return closed_;
  }
  std::string Written() const override {
    if (!closed_) return "";
    return fs::path(path_).filename().string() + " (" + std::to_string(video_->frames()) +
           " frames)";
  }

 private:
  std::unique_ptr<TrackVideo> video_;
  std::string path_;
  bool closed_ = false;
};

class Progress final : public RunSink {
 public:
  Progress(std::string prefix, std::optional<std::size_t> frames, std::FILE* out)
      : prefix_(std::move(prefix)), frames_(frames), out_(out) {}
  bool Add(const RunFrame&, std::string*) override {
    ++done_;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return true;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const double rate = s > 0 ? done_ / s : 0;
    std::fprintf(out_, "\r%s: frame %d", prefix_.c_str(), done_);
    if (frames_ && rate > 0)
      std::fprintf(out_, " of %zu, %.1f frames/s, ETA %.0f s   ", *frames_, rate,
                   (double(*frames_) - done_) / rate);
    else
      std::fprintf(out_, ", %.1f frames/s   ", rate);
    std::fflush(out_);
    return true;
  }
  bool Finish(const RunSummary&, std::string*) override {
    std::fprintf(out_, "\n");
    return true;
  }

 private:
  std::string prefix_;
  std::optional<std::size_t> frames_;
  std::FILE* out_;
  int done_ = 0;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

}  // namespace

std::unique_ptr<RunSink> ProgressSink(const std::string& prefix, std::optional<std::size_t> frames,
                                      std::FILE* out) {
  return std::make_unique<Progress>(prefix, frames, out);
}

std::unique_ptr<RunSink> TracksJsonlSink(const std::string& path, std::string* error) {
  auto s = std::make_unique<TracksJsonl>();
  return s->Open(path, error) ? std::move(s) : nullptr;
}

std::unique_ptr<RunSink> MotCsvSink(const std::string& path, std::string* error) {
  auto s = std::make_unique<MotCsv>();
  return s->Open(path, error) ? std::move(s) : nullptr;
}

std::unique_ptr<RunSink> GroundTruthCsvSink(const std::string& path) {
  return std::make_unique<GroundTruthCsv>(path);
}

std::unique_ptr<RunSink> CommandsJsonlSink(const std::string& path, std::string* error) {
  auto s = std::make_unique<CommandsJsonl>();
  return s->Open(path, error) ? std::move(s) : nullptr;
}

std::unique_ptr<RunSink> SimilarityPlotSink(const std::string& path) {
  return std::make_unique<SimilarityPlot>(path);
}

std::unique_ptr<RunSink> MapFilesSink(const std::string& dir, Navigator& navigator) {
  return std::make_unique<MapFiles>(dir, navigator);
}

std::unique_ptr<RunSink> SnapshotSink(const std::string& dir, int max) {
  return std::make_unique<Snapshots>(dir, max);
}

std::unique_ptr<RunSink> VideoSink(const std::string& path, double fps, std::string* error) {
  auto video = TrackVideo::Create(path, fps, error);
  if (!video) return nullptr;
  return std::make_unique<Video>(std::move(video), path);
}

std::unique_ptr<TrackOutputs> TrackOutputs::Open(const TrackOutputOptions& o, Navigator* navigator,
                                                 std::string* error) {
  if (o.snapshots < 0) {
    *error = "--snapshots must be >= 0";
    return nullptr;
  }
  if (o.navigation && !navigator) {
    *error = "the map files need the run's navigator";
    return nullptr;
  }
  std::unique_ptr<TrackOutputs> out(new TrackOutputs);
  out->options_ = o;
  const fs::path dir(o.dir);
  out->lock_ = OutputLock::Acquire(o.dir, error);  // makes the folder
  if (!out->lock_) return nullptr;
  auto jsonl = TracksJsonlSink((dir / "tracks.jsonl").string(), error);
  if (!jsonl) return nullptr;
  auto mot = MotCsvSink((dir / "tracks_mot.csv").string(), error);
  if (!mot) return nullptr;
  if (!WriteTextFile((dir / "config.yaml").string(), o.config_yaml, error)) return nullptr;
  out->sinks_.push_back(std::move(jsonl));
  out->sinks_.push_back(std::move(mot));
  out->sinks_.push_back(SimilarityPlotSink((dir / "similarity.png").string()));
  out->sinks_.push_back(SnapshotSink(o.dir, o.snapshots));
  if (!o.video.empty()) {
    auto video = VideoSink(o.video, o.video_fps, error);
    if (!video) return nullptr;
    out->sinks_.push_back(std::move(video));
  }
  if (o.navigation) {
    auto commands = CommandsJsonlSink((dir / "commands.jsonl").string(), error);
    if (!commands) return nullptr;
    out->sinks_.push_back(std::move(commands));
    out->sinks_.push_back(MapFilesSink(o.dir, *navigator));
  }
  out->sinks_.push_back(GroundTruthCsvSink((dir / "gt.csv").string()));
  return out;
}

std::vector<RunSink*> TrackOutputs::sinks() const {
  std::vector<RunSink*> v;
  for (const auto& s : sinks_) v.push_back(s.get());
  return v;
}

std::string TrackOutputs::Written() const {
  std::string list = "config.yaml";
  for (const auto& s : sinks_)
    if (const std::string w = s->Written(); !w.empty()) list += ", " + w;
  return list;
}

namespace {

class DetectionJsonLines final : public DetectionSink {
 public:
  explicit DetectionJsonLines(std::ostream* out) : out_(out) {}
  bool Open(const std::string& path, std::string* error) {
    return MakeParentDirectories(path, error) && file_.Open(path, error);
  }
  bool Add(const Frame& frame, const DetectionResult& r, std::string* error) override {
    return Emit(DetectionJson(frame, r), error);
  }
  bool Failed(int sequence, const std::string& name, const std::string& why,
              std::string* error) override {
    return Emit(ErrorJson(sequence, name, why), error);
  }
  bool Finish(std::string* error) override { return !file_.is_open() || file_.Close(error); }
  std::string Written() const override {
    return file_.path().empty() || file_.failed() ? "" : file_.path();
  }

 private:
  bool Emit(const std::string& line, std::string* error) {
    if (out_) *out_ << line << std::endl;  // a line at a time, flushed
    return file_.path().empty() || file_.Write(line + "\n", error);
  }
  std::ostream* out_;
  RecordFile file_;
};

class AnnotatedImages final : public DetectionSink {
 public:
  AnnotatedImages(std::string base, int every, bool several)
      : base_(std::move(base)), every_(std::max(1, every)), several_(several) {}
  bool Add(const Frame& frame, const DetectionResult& r, std::string* error) override {
    if (!r.ok || frame.index % every_ != 0) return true;
    const std::string path = ImagePathFor(base_, frame.index, several_);
    if (!MakeParentDirectories(path, error) || !WriteAnnotatedImage(path, frame, r, error))
      return false;
    ++written_;
    return true;
  }
  std::string Written() const override {
    if (written_ == 0) return "";
    if (!several_) return base_;
    const fs::path p(base_);
    return std::to_string(written_) + " image(s) at " +
           (p.parent_path() / (p.stem().string() + "_NNNNNN" + p.extension().string())).string();
  }

 private:
  std::string base_;
  int every_;
  bool several_;
  int written_ = 0;
};

}  // namespace

std::unique_ptr<DetectionSink> DetectionJsonLinesSink(std::ostream* out, const std::string& path,
                                                      std::string* error) {
  auto s = std::make_unique<DetectionJsonLines>(out);
  if (!path.empty() && !s->Open(path, error)) return nullptr;
  return s;
}

std::unique_ptr<DetectionSink> AnnotatedImageSink(const std::string& base, int every,
                                                  bool several) {
  return std::make_unique<AnnotatedImages>(base, every, several);
}

std::string ImagePathFor(const std::string& base, int index, bool several) {
  if (!several) return base;
  const fs::path p(base);
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%06d", index);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

}  // namespace pptrack
