#include "pipeline/bench/thermal_eval.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <sstream>

#include "pipeline/files.hpp"
#include "pipeline/sim/thermal_synth.hpp"
#include "pipeline/stats.hpp"
#include "pipeline/timing.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

struct Candidate {
  std::string name;
  // Makes a fresh tracker: init(first frame, box) then track(frame) → box.
  std::function<std::function<ImageBox(const cv::Mat&)>(const cv::Mat&, const ImageBox&)> make;
};

std::vector<Candidate> Candidates() {
  std::vector<Candidate> c;
  // pptrack's tracker (bands, side starts) and the thesis's (one histogram, one start).
  for (bool thesis : {false, true})
    for (bool edges : {true, false}) {
      c.push_back({std::string(thesis ? "pptrack thesis mean shift, " : "pptrack mean shift, ") +
                       (edges ? "multi-feature" : "single-feature"),
                   [edges, thesis](const cv::Mat& g, const ImageBox& b) {
                     MeanShiftConfig cfg = thesis ? MeanShiftConfig::Thesis() : MeanShiftConfig{};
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
  // OpenCV's discriminative correlation-filter trackers (the contrib tracking module), default
  // parameters, on the grey frame as BGR (CSRT needs three channels; the conversion is in their
  // time); a frame they report no target in keeps the last box.
  auto contrib = [](std::function<cv::Ptr<cv::Tracker>()> create) {
    return [create](const cv::Mat& g, const ImageBox& b) {
      cv::Ptr<cv::Tracker> t = create();
      auto box = std::make_shared<ImageBox>(b);
      cv::Mat bgr;
      cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
      // The box clipped to the image: they throw on one that reaches out of it.
      t->init(bgr, cv::Rect(int(std::lround(b.x)), int(std::lround(b.y)), int(std::lround(b.width)),
                            int(std::lround(b.height))) &
                       cv::Rect(0, 0, g.cols, g.rows));
      return std::function<ImageBox(const cv::Mat&)>([t, box](const cv::Mat& f) {
        cv::Mat colour;
        cv::cvtColor(f, colour, cv::COLOR_GRAY2BGR);
        cv::Rect r;
        if (t->update(colour, r)) *box = {float(r.x), float(r.y), float(r.width), float(r.height)};
        return *box;
      });
    };
  };
  c.push_back({"OpenCV CSRT", contrib([] { return cv::TrackerCSRT::create(); })});
  c.push_back({"OpenCV KCF", contrib([] { return cv::TrackerKCF::create(); })});
  return c;
}

// Every candidate over the sequences (frames[k][0] and truths[k][0] start it): Eq. (31)'s mean
// error and the IoU >= 0.5 share over the frames after the first whose truth is not empty, the
// frames with an error over 30 px, the median over `repeats` of the mean time per frame.
std::vector<ThermalTrackerFigures> Compare(const std::vector<const std::vector<cv::Mat>*>& frames,
                                           const std::vector<const std::vector<ImageBox>*>& truths,
                                           int repeats) {
  std::vector<ThermalTrackerFigures> out;
  for (const Candidate& candidate : Candidates()) {
    double error = 0;
    int far = 0, success = 0, scored = 0;
    std::vector<double> times;  // per repeat: ms per frame over all sequences
    for (int rep = 0; rep < repeats; ++rep) {
      double total_ms = 0;
      int n = 0;
      for (std::size_t q = 0; q < frames.size(); ++q) {
        const std::vector<cv::Mat>& f = *frames[q];
        const std::vector<ImageBox>& truth = *truths[q];
        auto track = candidate.make(f[0], truth[0]);
        for (std::size_t k = 1; k < f.size(); ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          const ImageBox b = track(f[k]);
          total_ms += MsSince(t0);
          ++n;
          if (rep > 0 || k >= truth.size() || truth[k].empty()) continue;
          const double e = BoxError(truth[k], b);
          error += e, far += e > 30, ++scored;
          success += IntersectionOverUnion(truth[k], b) >= 0.5;
        }
      }
      times.push_back(total_ms / std::max(1, n));
    }
    ThermalTrackerFigures r;
    r.name = candidate.name;
    r.mae_px = error / std::max(1, scored);
    r.success = double(success) / std::max(1, scored);
    r.ms_per_frame = Median(times);
    r.far_frames = far;
    out.push_back(r);
  }
  return out;
}

}  // namespace

std::vector<double> TrackErrors(const std::vector<ImageBox>& truth, const TrackerRun& run,
                                double* mean) {
  std::vector<double> errors;
  double sum = 0;
  int scored = 0;
  for (std::size_t i = 1; i < run.frames.size() && i < truth.size(); ++i) {
    // NaN where the target is not visible: no error to score there.
    errors.push_back(truth[i].empty() ? NAN : BoxError(truth[i], run.frames[i].box));
    if (!truth[i].empty()) sum += errors.back(), ++scored;
  }
  *mean = sum / double(std::max(1, scored));
  return errors;
}

bool TrackWithEach(ImageSequence& seq, const std::vector<MeanShiftConfig>& configs,
                   const ImageBox& init, std::vector<TrackerRun>* out, std::string* error) {
  std::vector<MeanShiftTracker> trackers(configs.begin(), configs.end());
  out->assign(configs.size(), TrackerRun{});
  cv::Mat grey;
  if (!seq.Read(0, &grey, error)) return false;
  MeanShiftResult first;
  first.box = init, first.rho = 1, first.distance = 0;
  for (std::size_t k = 0; k < trackers.size(); ++k) {
    if (!trackers[k].Init(grey, init, error)) return false;
    (*out)[k].frames = {first};
  }
  for (std::size_t i = 1; i < seq.size(); ++i) {
    if (!seq.Read(i, &grey, error)) return false;
    for (std::size_t k = 0; k < trackers.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      (*out)[k].frames.push_back(trackers[k].Track(grey));
      (*out)[k].ms_per_frame += MsSince(t0) / double(seq.size() - 1);
    }
  }
  return true;
}

bool RunThermalDetectors(ImageSequence& seq, const ThermalDetectOptions& o,
                         const std::string& csv_path, const std::string& strip_path,
                         ThermalDetectResult* result, std::string* error) {
  std::ostringstream csv;
  csv << "frame,detector,x,y,w,h\n";
  ThermalDetectResult& r = *result;
  const bool scored = !o.annotations_dir.empty();
  std::vector<cv::Mat> tiles;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    cv::Mat grey;
    if (!seq.Read(i, &grey, error)) return false;
    const std::string stem = fs::path(seq.file(i)).stem().string();
    std::vector<ImageBox> truth, warm, cas;
    if (scored && !ReadVocBoxes((fs::path(o.annotations_dir) / (stem + ".xml")).string(), "person",
                                &truth, error))
      return false;
    if (!scored && o.target_only && i < seq.truth().size() && !seq.truth()[i].empty())
      truth = {seq.truth()[i]};
    r.truths += int(truth.size());
    if (o.warm) {
      const auto t0 = std::chrono::steady_clock::now();
      warm = DetectWarmRegions(grey, o.warm_config);
      r.warm_ms += MsSince(t0);
      r.warm += ScoreDetections(truth, warm);
    }
    if (o.cascade) {
      const auto t0 = std::chrono::steady_clock::now();
      cas = o.cascade->Detect(grey);
      r.cascade_ms += MsSince(t0);
      r.cascade += ScoreDetections(truth, cas);
    }
    for (const auto* set : {&warm, &cas})
      for (const ImageBox& b : *set)
        csv << stem << ',' << (set == &warm ? "warm" : "cascade") << ',' << b.x << ',' << b.y << ','
            << b.width << ',' << b.height << '\n';
    if (tiles.size() < 6) {  // the first frames: truth white, warm green, cascade orange
      cv::Mat tile;
      cv::cvtColor(grey, tile, cv::COLOR_GRAY2BGR);
      auto rect = [](const ImageBox& b) { return cv::Rect2f(b.x, b.y, b.width, b.height); };
      for (const ImageBox& b : truth) cv::rectangle(tile, rect(b), {255, 255, 255}, 2);
      for (const ImageBox& b : warm) cv::rectangle(tile, rect(b), {0, 220, 0}, 3);
      for (const ImageBox& b : cas) cv::rectangle(tile, rect(b), {0, 140, 255}, 3);
      cv::resize(tile, tile, cv::Size(480, tile.rows * 480 / std::max(1, tile.cols)));
      if (!tiles.empty() && tile.size() != tiles[0].size()) cv::resize(tile, tile, tiles[0].size());
      tiles.push_back(tile);
    }
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  if (!WriteTextFile(csv_path, csv.str(), error)) return false;
  errno = 0;
  if (!cv::imwrite(strip_path, strip)) {
    *error = WriteError(strip_path, errno);
    return false;
  }
  return true;
}

std::vector<ThermalTrackerFigures> CompareThermalTrackers(ThermalCondition condition, int seeds,
                                                          int frames, int repeats,
                                                          std::string* sequence) {
  std::vector<ThermalSequence> seqs;
  for (int seed = 1; seed <= seeds; ++seed)
    seqs.push_back(MakeThermalSequence(condition, std::uint64_t(seed), frames));
  *sequence = seqs[0].name;
  std::vector<const std::vector<cv::Mat>*> f;
  std::vector<const std::vector<ImageBox>*> t;
  for (const ThermalSequence& s : seqs) f.push_back(&s.frames), t.push_back(&s.truth);
  return Compare(f, t, repeats);
}

bool CompareThermalTrackers(ImageSequence& seq, int repeats,
                            std::vector<ThermalTrackerFigures>* rows, std::string* error) {
  if (seq.truth().empty() || seq.truth()[0].empty()) {
    *error = "no ground truth with the target in the first frame to start the trackers from";
    return false;
  }
  std::vector<cv::Mat> frames(seq.size());
  for (std::size_t i = 0; i < seq.size(); ++i)
    if (!seq.Read(i, &frames[i], error)) return false;
  *rows = Compare({&frames}, {&seq.truth()}, repeats);
  return true;
}

std::vector<PoseTableRow> PoseDistanceTable(const PoseModel& model,
                                            const std::vector<std::string>& labels,
                                            const std::vector<HuFeature>& features) {
  std::vector<PoseTableRow> rows;
  for (const std::string& l : labels)
    if (std::none_of(rows.begin(), rows.end(), [&](const PoseTableRow& r) { return r.label == l; }))
      rows.push_back({l, {}, 0, 0, 0});
  for (PoseTableRow& row : rows) {
    row.mean_distance.assign(model.classes().size(), 0);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] != row.label) continue;
      const PoseMatch m = model.Classify(features[i]);
      for (std::size_t c = 0; c < row.mean_distance.size(); ++c)
        row.mean_distance[c] += m.distances[c];
      ++row.n, row.named += m.name == row.label, row.rejected += m.name.empty();
    }
    for (double& d : row.mean_distance) d /= row.n;
  }
  return rows;
}

}  // namespace pptrack
