#include "pipeline/bench/clustering_measure.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "mapping/navigation.hpp"
#include "mapping/occupancy.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/report/output.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/stats.hpp"
#include "pipeline/timing.hpp"

namespace fs = std::filesystem;

namespace pptrack {
namespace {

using Clock = std::chrono::steady_clock;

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

std::string Num(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

}  // namespace

bool LoadClusteringInputs(const ClusteringInputSpec& spec, std::vector<ClusteringInput>* inputs,
                          std::string* error) {
  const CameraIntrinsics k;
  for (const std::string& path : spec.paths) {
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
      ClusteringInput in;
      in.name = f;
      if (!LoadPcdFrame(f, k, &in.frame, error)) return false;
      inputs->push_back(std::move(in));
    }
  }
  for (const std::string& size : spec.sizes) {
    for (int n : spec.crowds) {
      const std::string sim_spec = "sim:crowd?people=" + std::to_string(n) + "&size=" + size +
                                   "&frames=" + std::to_string(spec.sim_frame + 1);
      std::string name;
      SimOptions o;
      if (!ParseSimSpec(sim_spec, &name, &o, error)) return false;
      auto sim = Simulator::Create(name, o, error);
      if (!sim) {
        *error = sim_spec + ": " + *error;
        return false;
      }
      ClusteringInput in;
      in.name = "crowd " + std::to_string(n) + " @ " + size;
      in.people = n;
      std::vector<GroundTruth> truth;
      if (!sim->Seek(spec.sim_frame) || !sim->Next(&in.frame, &truth)) {
        *error = sim_spec + ": cannot render frame " + std::to_string(spec.sim_frame);
        return false;
      }
      in.truth = truth;
      inputs->push_back(std::move(in));
    }
  }
  return true;
}

ReferenceConfig ReferenceConfigFor(const PipelineConfig& c, const CameraIntrinsics& intrinsics,
                                   const std::string& default_svm) {
  ReferenceConfig rc;
  rc.svm_path = c.hog.svm_path.empty() ? default_svm : c.hog.svm_path;
  rc.intrinsics = intrinsics;
  rc.voxel_size_m = c.voxel.leaf_size_m;
  rc.min_depth_m = c.voxel.min_depth_m, rc.max_depth_m = c.voxel.max_depth_m;
  rc.min_height_m = c.person.min_height_m, rc.max_height_m = c.person.max_height_m;
  rc.min_width_m = c.person.min_width_m, rc.max_width_m = c.person.max_width_m;
  rc.heads_min_distance_m = c.person.heads_min_distance_m;
  return rc;
}

bool MeasureClustering(const ClusteringInput& in, PipelineConfig config, const std::string& setting,
                       PclReferenceDetector* reference, const ClusteringMeasureOptions& a,
                       ClusteringRow* row, std::string* error) {
  TrackingConfig tc;
  tc.detection = std::move(config);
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
  std::vector<double> vox, gnd, clu, sub, hog, det, trk, map, part, spread_all, pcl;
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
    const int steps = NavigationConfig{}.spread_steps();
    auto t1 = Clock::now();
    spread.BeginInsert(points, r.T_world_camera.translation(), {}, steps);
    double longest = 0, all = 0;
    for (bool more = true; more;) {
      more = spread.Continue();
      const double ms = MsSince(t1);
      longest = std::max(longest, ms), all += ms;
      t1 = Clock::now();
    }
    part.push_back(longest);
    spread_all.push_back(all);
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
  row->map_spread = Median(spread_all);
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

std::string ClusteringTableHeader() {
  char line[512];
  std::snprintf(
      line, sizeof(line),
      "%-24s %-14s %8s %7s %6s %6s %6s %6s %7s %6s %6s %6s %7s %7s %5s %6s %6s %6s %6s %7s "
      "%6s %5s/%-4s %9s %9s\n",
      "input", "setting", "points", "voxel", "above", "vox", "gnd", "clu", "sub", "hog", "det",
      "trk", "map", "spread", "/map", "part", "frame", "PCL", "ratio", "people", "found", "PCL",
      "both", "P/R ours", "P/R PCL");
  return line;
}

std::string ClusteringTableRow(const ClusteringRow& row) {
  const double ratio = row.detection / row.pcl_ms;
  char line[512];
  std::snprintf(
      line, sizeof(line),
      "%-24s %-14s %8zu %7zu %6zu %6.2f %6.2f %6.2f %7.2f %6.2f %6.2f %6.2f %7.2f %7.2f %5.2f "
      "%6.2f %6.2f %6s %6s %7s %6d %4s/%-4s %4s/%-4s %4s/%-4s\n",
      row.input.substr(std::size_t(std::max<int>(0, int(row.input.size()) - 24))).c_str(),
      row.setting.c_str(), row.points_in, row.points_voxel, row.points_above, row.voxel, row.ground,
      row.cluster, row.subcluster, row.hog, row.detection, row.tracking, row.map, row.map_spread,
      row.map_spread / row.map, row.map_part, row.frame_ms(), Num(row.pcl_ms, 2).c_str(),
      Num(ratio, 3).c_str(),
      row.truth >= 0 ? (std::to_string(row.truth) + "/" + std::to_string(row.people)).c_str() : "-",
      row.ours, row.pcl >= 0 ? std::to_string(row.pcl).c_str() : "-",
      row.both >= 0 ? std::to_string(row.both).c_str() : "-", Num(row.ours_precision, 2).c_str(),
      Num(row.ours_recall, 2).c_str(), Num(row.pcl_precision, 2).c_str(),
      Num(row.pcl_recall, 2).c_str());
  return line;
}

std::string ClusteringCsvHeader() {
  return "input,setting,points_in,points_voxel,points_above_ground,clusters,people_simulated,"
         "people_visible,found_pptrack,found_pcl,found_both,voxel_ms,ground_ms,cluster_ms,"
         "subcluster_ms,hog_ms,detection_ms,tracking_ms,map_ms,map_spread_ms,map_part_ms,frame_ms,"
         "pcl_ms,ratio,"
         "precision_pptrack,"
         "recall_pptrack,precision_pcl,recall_pcl\n";
}

std::string ClusteringCsvRow(const ClusteringRow& row) {
  const double ratio = row.detection / row.pcl_ms;
  std::ostringstream csv;
  csv << '"' << row.input << "\"," << row.setting << ',' << row.points_in << ',' << row.points_voxel
      << ',' << row.points_above << ',' << row.clusters << ',' << row.people << ',' << row.truth
      << ',' << row.ours << ',' << row.pcl << ',' << row.both << ',' << row.voxel << ','
      << row.ground << ',' << row.cluster << ',' << row.subcluster << ',' << row.hog << ','
      << row.detection << ',' << row.tracking << ',' << row.map << ',' << row.map_spread << ','
      << row.map_part << ',' << row.frame_ms() << ',' << Num(row.pcl_ms, 4) << ',' << Num(ratio, 4)
      << ',' << Num(row.ours_precision, 3) << ',' << Num(row.ours_recall, 3) << ','
      << Num(row.pcl_precision, 3) << ',' << Num(row.pcl_recall, 3) << "\n";
  return csv.str();
}

bool WriteClusteringPlot(const std::vector<ClusteringRow>& rows, const std::string& png,
                         std::string* error) {
  // Growth of cost: time per frame against points per frame and against people per frame.
  PlotSeries op{"pptrack detection", {200, 40, 40}, {}}, pp{"PCL app", {40, 90, 200}, {}};
  PlotSeries on{"pptrack detection", {200, 40, 40}, {}}, pn{"PCL app", {40, 90, 200}, {}};
  for (const ClusteringRow& r : rows) {
    if (r.setting != rows.front().setting) continue;  // the first setting of a sweep
    op.xy.push_back({r.points_in / 1000.0, r.detection});
    if (std::isfinite(r.pcl_ms)) pp.xy.push_back({r.points_in / 1000.0, r.pcl_ms});
    if (r.people > 0 && r.points_in == 640 * 480) {  // one resolution: people alone change
      on.xy.push_back({double(r.people), r.detection});
      if (std::isfinite(r.pcl_ms)) pn.xy.push_back({double(r.people), r.pcl_ms});
    }
  }
  return WritePlotPanels(
      png,
      {{"time per frame against points", "points per frame [thousands]", "ms per frame", {op, pp}},
       {"time per frame against people (640x480 crowds)",
        "people in the scene",
        "ms per frame",
        {on, pn}}},
      error);
}

}  // namespace pptrack
