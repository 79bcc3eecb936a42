// `pptrack bench clustering` (issue 9): every stage's time, the points in and out of each, and the
// people found, on recorded clouds and on simulator crowds of 1–30 people at three resolutions,
// with PCL's GroundBasedPeopleDetectionApp on the same frames in the same run; a table, a CSV and
// a plot of time per frame against points and against people; `--sweep` for tuning.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mapping/navigation.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/report/output.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tools/cli_common.hpp"
#include "tools/pcl_reference.hpp"

namespace fs = std::filesystem;

namespace pptrack::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct ClusteringArgs {
  std::vector<std::string> inputs;  // PCD files or directories
  std::string crowds = "1,5,10,20,30";
  std::string sizes = "320x240,640x480,1280x960";
  int repeats = 20;
  int frame = 30;            // the simulator frame measured (people walked into place)
  double match_m = 0.10;     // both detectors found a person: feet this close
  double truth_m = 0.30;     // a detection is a true positive this close to a visible person
  float min_visible = 0.5f;  // ground truth counts from this visible fraction
  std::string sweep;         // name=v1,v2,...
  std::string out = "out/bench_clustering";
  bool pcl = true;
  DetectorOptions detector;
};

struct Input {
  std::string name;
  Frame frame;
  std::optional<std::vector<GroundTruth>> truth;
  int people = -1;  // simulated people (all, seen or not)
};

struct Row {
  std::string input, setting;
  std::size_t points_in = 0, points_voxel = 0, points_above = 0;
  int clusters = 0, ours = 0, pcl = -1, both = -1, truth = -1, people = -1;
  double voxel = 0, ground = 0, cluster = 0, subcluster = 0, hog = 0, detection = 0, tracking = 0,
         map = 0, map_part = 0, pcl_ms = NAN;
  double ours_precision = NAN, ours_recall = NAN, pcl_precision = NAN, pcl_recall = NAN;
};

/// Greedy one-to-one matching within `tol`: how many of `a` have a partner in `b`.
int Matched(const std::vector<Eigen::Vector2f>& a, const std::vector<Eigen::Vector2f>& b,
            double tol) {
  std::vector<char> used(b.size(), 0);
  int n = 0;
  for (const auto& p : a) {
    int best = -1;
    double best_d = tol;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = (p - b[j]).norm();
      if (!used[j] && d <= best_d) best = int(j), best_d = d;
    }
    if (best >= 0) used[std::size_t(best)] = 1, ++n;
  }
  return n;
}

std::vector<int> ParseInts(const std::string& text, std::string* error, const char* what) {
  std::vector<int> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      const int n = std::stoi(item, &used);
      if (used != item.size() || n < 1) throw std::invalid_argument(item);
      v.push_back(n);
    } catch (const std::exception&) {
      *error = std::string(what) + ": '" + item + "' is not a whole number >= 1";
      return {};
    }
  }
  return v;
}

bool LoadInputs(const ClusteringArgs& a, std::vector<Input>* inputs, std::string* error) {
  const CameraIntrinsics k;
  for (const std::string& path : a.inputs) {
    std::vector<std::string> files;
    if (fs::is_directory(path)) {
      for (const auto& e : fs::directory_iterator(path))
        if (e.path().extension() == ".pcd") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      if (files.empty()) {
        *error = path + ": no .pcd file in this directory";
        return false;
      }
    } else {
      files.push_back(path);
    }
    for (const std::string& f : files) {
      Input in;
      in.name = f;
      if (!LoadPcdFrame(f, k, &in.frame, error)) return false;
      inputs->push_back(std::move(in));
    }
  }
  if (a.crowds.empty() || a.sizes.empty()) return true;
  const std::vector<int> crowds = ParseInts(a.crowds, error, "--crowds");
  if (crowds.empty()) return false;
  std::stringstream ss(a.sizes);
  for (std::string size; std::getline(ss, size, ',');) {
    for (int n : crowds) {
      const std::string spec = "sim:crowd?people=" + std::to_string(n) + "&size=" + size +
                               "&frames=" + std::to_string(a.frame + 1);
      std::string name;
      SimOptions o;
      if (!ParseSimSpec(spec, &name, &o, error)) return false;
      auto sim = Simulator::Create(name, o, error);
      if (!sim) {
        *error = spec + ": " + *error;
        return false;
      }
      Input in;
      in.name = "crowd " + std::to_string(n) + " @ " + size;
      in.people = n;
      std::vector<GroundTruth> truth;
      if (!sim->Seek(a.frame) || !sim->Next(&in.frame, &truth)) {
        *error = spec + ": cannot render frame " + std::to_string(a.frame);
        return false;
      }
      in.truth = truth;
      inputs->push_back(std::move(in));
    }
  }
  return true;
}

/// One input with one detector setting: `repeats` runs of pptrack's stages and PCL's app.
bool Measure(const ClusteringArgs& a, const Input& in, const DetectorOptions& opt,
             const std::string& setting, PclReferenceDetector* reference, Row* row,
             std::string* error) {
  TrackingConfig tc;
  if (!opt.ToConfig(&tc.detection, error)) return false;
  // One ground plane for both detectors: the user's, else pptrack's first estimate.
  if (!tc.detection.ground_coeffs) {
    auto probe = PeopleDetector::Create(tc.detection, error);
    if (!probe) return false;
    const DetectionResult r = probe->Detect(in.frame);
    if (!r.ok) {
      *error = in.name + ": " + r.error;
      return false;
    }
    tc.detection.ground_coeffs = r.ground.coeffs;
  }
  auto tracking = PeopleTracking::Create(tc, error);
  if (!tracking) return false;
  std::vector<double> vox, gnd, clu, sub, hog, det, trk, map, part, pcl;
  TrackingResult r;
  std::vector<ReferencePerson> theirs;
  // The two detectors alternate repeat by repeat, so a slow spell of the machine falls on both;
  // the octree insertion, which churns far more memory than either, runs in its own loop after.
  for (int k = 0; k < a.repeats; ++k) {
    // The colour image is part of the detector's work (PCL's app builds it inside compute()).
    auto t0 = Clock::now();
    Frame f = in.frame;
    f.image = ImageFromCloud(*in.frame.cloud, in.frame.intrinsics);
    const double image = MsSince(t0);
    t0 = Clock::now();
    r = tracking->Process(f);
    const double process = MsSince(t0);
    if (!r.detection.ok) {
      *error = in.name + ": " + r.detection.error;
      return false;
    }
    const StageTimes& s = r.detection.times;
    vox.push_back(s.voxel_ms), gnd.push_back(s.ground_ms), clu.push_back(s.cluster_ms);
    sub.push_back(s.subcluster_ms), hog.push_back(s.hog_ms), det.push_back(image + s.total_ms);
    trk.push_back(std::max(0.0, process - s.total_ms));
    if (reference) {
      t0 = Clock::now();
      reference->Detect(in.frame.cloud, *tc.detection.ground_coeffs, &theirs);
      pcl.push_back(MsSince(t0));
    }
  }
  // Mapping: this frame's voxel cloud into a fresh octree, as `track --map` inserts it.
  std::vector<Eigen::Vector3f> points;
  if (r.detection.filtered)
    for (const auto& p : *r.detection.filtered)
      points.push_back(r.T_world_camera * p.getVector3fMap());
  for (int k = 0; k < a.repeats; ++k) {
    OccupancyMap octree{OccupancyConfig{}};
    const auto t0 = Clock::now();
    octree.Insert(points, r.T_world_camera.translation());
    map.push_back(MsSince(t0));
    // The same insertion spread over the frames until the next map frame, as track does: the
    // longest part is what the worst frame of the cycle pays.
    OccupancyMap spread{OccupancyConfig{}};
    const int steps = NavigationConfig{}.map_every;
    auto t1 = Clock::now();
    spread.BeginInsert(points, r.T_world_camera.translation(), {}, steps);
    double longest = 0;
    for (bool more = true; more;) {
      more = spread.Continue();
      longest = std::max(longest, MsSince(t1));
      t1 = Clock::now();
    }
    part.push_back(longest);
  }
  row->input = in.name;
  row->setting = setting;
  row->points_in = r.detection.points_in;
  row->points_voxel = r.detection.points_filtered;
  row->points_above = r.detection.points_above_ground;
  row->clusters = r.detection.clusters;
  row->ours = int(r.detection.people.size());
  row->people = in.people;
  row->voxel = Median(vox), row->ground = Median(gnd), row->cluster = Median(clu);
  row->subcluster = Median(sub), row->hog = Median(hog), row->detection = Median(det);
  row->tracking = Median(trk), row->map = Median(map), row->map_part = Median(part);
  // Floor positions: pptrack's feet and PCL's (above PCL's own confidence minimum).
  auto floor = [&](const Eigen::Vector3f& foot) {
    const Eigen::Vector3f w = r.T_world_camera * foot;
    return Eigen::Vector2f(w.x(), w.y());
  };
  std::vector<Eigen::Vector2f> ours, pcls, truth;
  for (const auto& p : r.detection.people) ours.push_back(floor(p.foot));
  if (reference) {
    const double min_conf = DefaultHogBounds(HogClassifierKind::kPcl).min_confidence;
    for (const auto& p : theirs)
      if (p.confidence > min_conf) pcls.push_back(floor(p.foot));
    row->pcl_ms = Median(pcl);
    row->pcl = int(pcls.size());
    // The same person for both: feet (head centroid dropped on the ground, as PCL's
    // getTBottom) within --match; PCL's getTCenter is its box's centre, not the points' mean.
    row->both = Matched(ours, pcls, a.match_m);
  }
  if (in.truth) {
    for (const GroundTruth& g : *in.truth)
      if (g.visible_fraction >= a.min_visible) truth.push_back(g.position);
    row->truth = int(truth.size());
    const int tp = Matched(ours, truth, a.truth_m);
    row->ours_precision = ours.empty() ? NAN : double(tp) / ours.size();
    row->ours_recall = truth.empty() ? NAN : double(tp) / truth.size();
    if (reference) {
      const int tq = Matched(pcls, truth, a.truth_m);
      row->pcl_precision = pcls.empty() ? NAN : double(tq) / pcls.size();
      row->pcl_recall = truth.empty() ? NAN : double(tq) / truth.size();
    }
  }
  return true;
}

/// `--sweep name=v1,v2`: the detector options of each setting.
bool SweepSettings(const ClusteringArgs& a,
                   std::vector<std::pair<std::string, DetectorOptions>>* settings,
                   std::string* error) {
  if (a.sweep.empty()) {
    settings->push_back({"default", a.detector});
    return true;
  }
  const auto eq = a.sweep.find('=');
  const std::string name = a.sweep.substr(0, eq);
  std::stringstream ss(eq == std::string::npos ? "" : a.sweep.substr(eq + 1));
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const float v = std::strtof(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) {
      *error = "--sweep: '" + item + "' is not a number";
      return false;
    }
    DetectorOptions o = a.detector;
    if (name == "voxel")
      o.voxel = v;
    else if (name == "cluster-tolerance")
      o.cluster_tolerance = v;
    else if (name == "min-confidence")
      o.min_confidence = v;
    else if (name == "heads-min-distance")
      o.person.heads_min_distance_m = v;
    else if (name == "min-height")
      o.min_height = v;
    else if (name == "max-depth")
      o.max_depth = v;
    else {
      *error = "--sweep: cannot sweep '" + name +
               "' (voxel, cluster-tolerance, min-confidence, heads-min-distance, min-height, "
               "max-depth)";
      return false;
    }
    settings->push_back({name + "=" + item, o});
  }
  if (settings->empty()) {
    *error = "--sweep: expected name=v1,v2,..., got '" + a.sweep + "'";
    return false;
  }
  return true;
}

std::string Num(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

int RunClusteringBench(ClusteringArgs a) {
  if (a.repeats < 1 || a.frame < 0) {
    std::cerr << "pptrack bench clustering: need --repeats >= 1 and --frame >= 0\n";
    return 2;
  }
  const std::string data = DataDir();
  DetectorOptions& opt = a.detector;
  if (opt.svm_path.empty() && opt.classifier != "opencv" && opt.classifier != "none")
    opt.svm_path = data + "/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  std::string error;
  std::vector<std::pair<std::string, DetectorOptions>> settings;
  if (!SweepSettings(a, &settings, &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    return 2;
  }
  std::vector<Input> inputs;
  if (!LoadInputs(a, &inputs, &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    return 1;
  }
  if (inputs.empty()) {
    std::cerr << "pptrack bench clustering: no input (give PCD files or keep --crowds)\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  std::ofstream csv(fs::path(a.out) / "clustering.csv");
  if (ec || !csv) {
    std::cerr << "pptrack bench clustering: " << a.out << ": cannot write there\n";
    return 2;
  }
  csv << "input,setting,points_in,points_voxel,points_above_ground,clusters,people_simulated,"
         "people_visible,found_pptrack,found_pcl,found_both,voxel_ms,ground_ms,cluster_ms,"
         "subcluster_ms,hog_ms,detection_ms,tracking_ms,map_ms,map_part_ms,frame_ms,pcl_ms,ratio,"
         "precision_pptrack,"
         "recall_pptrack,precision_pcl,recall_pcl\n";
  std::printf(
      "bench clustering: %zu inputs x %zu setting(s), %d repeats each, medians [ms], one "
      "core; HOG: %s; PCL's app on the same frames with the same settings and ground "
      "plane%s\n",
      inputs.size(), settings.size(), a.repeats,
      opt.classifier == "opencv" ? "OpenCV's people detector"
      : opt.svm_path.empty()     ? "none"
                                 : "PCL's SVM (as PCL's app)",
      a.pcl ? "" : " (off: --no-pcl)");
  std::printf(
      "%-24s %-14s %8s %7s %6s %6s %6s %6s %7s %6s %6s %6s %7s %6s %6s %6s %6s %7s %6s "
      "%5s/%-4s %9s %9s\n",
      "input", "setting", "points", "voxel", "above", "vox", "gnd", "clu", "sub", "hog", "det",
      "trk", "map", "part", "frame", "PCL", "ratio", "people", "found", "PCL", "both", "P/R ours",
      "P/R PCL");
  std::vector<Row> rows;
  int status = 0;
  // PCL's app with the same settings and the frame's own camera.
  auto make_reference = [&](const DetectorOptions& o, const CameraIntrinsics& k,
                            std::string* e) -> std::unique_ptr<PclReferenceDetector> {
    PipelineConfig c;
    if (!o.ToConfig(&c, e)) return nullptr;
    ReferenceConfig rc;
    rc.svm_path = c.hog.svm_path.empty()
                      ? data + "/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml"
                      : c.hog.svm_path;
    rc.intrinsics = k;
    rc.voxel_size_m = c.voxel.leaf_size_m;
    rc.min_depth_m = c.voxel.min_depth_m, rc.max_depth_m = c.voxel.max_depth_m;
    rc.min_height_m = c.person.min_height_m, rc.max_height_m = c.person.max_height_m;
    rc.min_width_m = c.person.min_width_m, rc.max_width_m = c.person.max_width_m;
    rc.heads_min_distance_m = c.person.heads_min_distance_m;
    return PclReferenceDetector::Create(rc, e);
  };
  for (const auto& [setting, o] : settings) {
    for (const Input& in : inputs) {
      Row row;
      const CameraIntrinsics& k = in.frame.intrinsics;
      DetectorOptions oi = o;
      char text[128];
      std::snprintf(text, sizeof(text), "%g,%g,%g,%g", k.fx, k.fy, k.cx, k.cy);
      oi.intrinsics_text = text;
      std::unique_ptr<PclReferenceDetector> reference;
      if (a.pcl) {
        reference = make_reference(oi, k, &error);
        if (!reference) {
          std::cerr << "pptrack bench clustering: " << error << " (--no-pcl runs without it)\n";
          return 1;
        }
      }
      PclReferenceDetector* ref = reference.get();
      if (!Measure(a, in, oi, setting, ref, &row, &error)) {
        std::cerr << "pptrack bench clustering: " << error << "\n";
        status = 1;
        continue;
      }
      const double ratio = row.detection / row.pcl_ms;
      std::printf(
          "%-24s %-14s %8zu %7zu %6zu %6.2f %6.2f %6.2f %7.2f %6.2f %6.2f %6.2f %7.2f %6.2f "
          "%6.2f %6s %6s %7s %6d %4s/%-4s %4s/%-4s %4s/%-4s\n",
          row.input.substr(std::max<int>(0, int(row.input.size()) - 24)).c_str(),
          row.setting.c_str(), row.points_in, row.points_voxel, row.points_above, row.voxel,
          row.ground, row.cluster, row.subcluster, row.hog, row.detection, row.tracking, row.map,
          row.map_part, row.detection + row.tracking + row.map_part, Num(row.pcl_ms, 2).c_str(),
          Num(ratio, 3).c_str(),
          row.truth >= 0 ? (std::to_string(row.truth) + "/" + std::to_string(row.people)).c_str()
                         : "-",
          row.ours, row.pcl >= 0 ? std::to_string(row.pcl).c_str() : "-",
          row.both >= 0 ? std::to_string(row.both).c_str() : "-",
          Num(row.ours_precision, 2).c_str(), Num(row.ours_recall, 2).c_str(),
          Num(row.pcl_precision, 2).c_str(), Num(row.pcl_recall, 2).c_str());
      std::fflush(stdout);
      csv << '"' << row.input << "\"," << row.setting << ',' << row.points_in << ','
          << row.points_voxel << ',' << row.points_above << ',' << row.clusters << ',' << row.people
          << ',' << row.truth << ',' << row.ours << ',' << row.pcl << ',' << row.both << ','
          << row.voxel << ',' << row.ground << ',' << row.cluster << ',' << row.subcluster << ','
          << row.hog << ',' << row.detection << ',' << row.tracking << ',' << row.map << ','
          << row.map_part << ',' << row.detection + row.tracking + row.map_part << ','
          << Num(row.pcl_ms, 4) << ',' << Num(ratio, 4) << ',' << Num(row.ours_precision, 3) << ','
          << Num(row.ours_recall, 3) << ',' << Num(row.pcl_precision, 3) << ','
          << Num(row.pcl_recall, 3) << "\n";
      rows.push_back(row);
    }
  }
  std::printf(
      "(people: visible / simulated; P/R: precision / recall of the detections against "
      "the people at least %.0f %% visible, within %.2f m on the floor; both: feet "
      "within %.2f m; det: pptrack's detection with building the colour image, as PCL's app "
      "does; ratio: det / PCL; trk: the tracker's update with this frame's detections; map: "
      "OctoMap insertion of the voxel cloud, which track --map does every %dth frame, spread "
      "over the frames until the next; part: the longest of those parts; frame: det + trk + "
      "part, the worst frame of one core)\n",
      100 * a.min_visible, a.truth_m, a.match_m, NavigationConfig{}.map_every);
  // Growth of cost: time per frame against points per frame and against people per frame.
  PlotSeries op{"pptrack detection", {200, 40, 40}, {}}, pp{"PCL app", {40, 90, 200}, {}};
  PlotSeries on{"pptrack detection", {200, 40, 40}, {}}, pn{"PCL app", {40, 90, 200}, {}};
  for (const Row& r : rows) {
    if (r.setting != rows.front().setting) continue;  // the first setting of a sweep
    op.xy.push_back({r.points_in / 1000.0, r.detection});
    if (std::isfinite(r.pcl_ms)) pp.xy.push_back({r.points_in / 1000.0, r.pcl_ms});
    if (r.people > 0 && r.points_in == 640 * 480) {  // one resolution: people alone change
      on.xy.push_back({double(r.people), r.detection});
      if (std::isfinite(r.pcl_ms)) pn.xy.push_back({double(r.people), r.pcl_ms});
    }
  }
  const std::string png = (fs::path(a.out) / "clustering.png").string();
  if (!WritePlotPanels(png,
                       {{"time per frame against points",
                         "points per frame [thousands]",
                         "ms per frame",
                         {op, pp}},
                        {"time per frame against people (640x480 crowds)",
                         "people in the scene",
                         "ms per frame",
                         {on, pn}}},
                       &error)) {
    std::cerr << "pptrack bench clustering: " << error << "\n";
    status = 1;
  }
  std::printf("bench clustering: %s/clustering.csv, %s\n", a.out.c_str(), png.c_str());
  return status;
}

}  // namespace

void AddClusteringBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<ClusteringArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "clustering",
      "Every stage's time, points and people on PCD files and simulator crowds, beside PCL's app");
  cmd->add_option("inputs", args->inputs, "PCD files or directories of them");
  cmd->add_option("--crowds", args->crowds,
                  "simulator crowds: people per scene, comma-separated; empty: none")
      ->capture_default_str();
  cmd->add_option("--sizes", args->sizes, "simulator resolutions WxH, comma-separated")
      ->capture_default_str();
  cmd->add_option("--frame", args->frame, "the simulator frame measured")->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "runs per input (medians)")->capture_default_str();
  cmd->add_option("--match", args->match_m, "both detectors found it: feet this close [m]")
      ->capture_default_str();
  cmd->add_option("--truth-match", args->truth_m,
                  "a detection this close to a visible simulated person is a true one [m]")
      ->capture_default_str();
  cmd->add_option("--min-visible", args->min_visible,
                  "simulated people count from this visible fraction")
      ->capture_default_str();
  cmd->add_option("--sweep", args->sweep,
                  "name=v1,v2,...: one run per value (voxel, cluster-tolerance, min-confidence, "
                  "heads-min-distance, min-height, max-depth)");
  cmd->add_option("--out", args->out, "directory of clustering.csv and clustering.png")
      ->capture_default_str();
  cmd->add_flag("!--no-pcl", args->pcl, "without PCL's app");
  args->detector.AddTo(cmd);
  cmd->callback([args, exit_code] { *exit_code = RunClusteringBench(*args); });
}

}  // namespace pptrack::cli
