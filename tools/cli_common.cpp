#include "tools/cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pptrack::cli {

std::optional<std::vector<float>> ParseNumberList(const std::string& text, std::size_t count) {
  std::vector<float> values;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const float v = std::strtof(item.c_str(), &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      return std::nullopt;
    values.push_back(v);
  }
  if (values.size() != count || (!text.empty() && text.back() == ',')) return std::nullopt;
  return values;
}

std::string DataDir() {
  if (const char* env = std::getenv("PPTRACK_DATA"); env && *env) return env;
  return PPTRACK_DEFAULT_DATA_DIR;
}

void DetectorOptions::AddTo(CLI::App* app) {
  auto in = [](CLI::Option* o, const char* group) { return o->group(group); };
  in(app->add_option("--intrinsics", intrinsics_text,
                     "fx,fy,cx,cy [px] (default 525,525,319.5,239.5)"),
     kCameraGroup);
  in(app->add_option("--voxel", voxel,
                     "voxel size [m]; also sets ground band, cluster tolerance and sizes, "
                     "height-map bin")
         ->capture_default_str(),
     kVoxelGroup);
  in(app->add_option("--min-depth", min_depth, "range crop: nearest z kept [m]")
         ->capture_default_str(),
     kVoxelGroup);
  in(app->add_option("--max-depth", max_depth, "range crop: farthest z kept [m]")
         ->capture_default_str(),
     kVoxelGroup);
  in(app->add_option("--ground", ground_text,
                     "ground plane a,b,c,d in the camera frame (any sign); default: automatic"),
     kGroundGroup);
  in(app->add_option("--ground-band", ground_band,
                     "points this close to the plane are ground [m] (default 2 x voxel)"),
     kGroundGroup);
  in(app->add_option("--ground-min-inliers", ground_min_inliers,
                     "a plane needs this many inliers, else the previous is kept (default "
                     "300 x 0.06 / voxel)"),
     kGroundGroup);
  in(app->add_option("--ground-max-tilt", ground.max_tilt_deg,
                     "the automatic plane's normal lies within this of the camera's up [deg]")
         ->capture_default_str(),
     kGroundGroup);
  in(app->add_option("--ground-iterations", ground.ransac_iterations,
                     "RANSAC plane hypotheses of the automatic estimate")
         ->capture_default_str(),
     kGroundGroup);
  in(app->add_option("--ground-seed", ground.seed, "RANSAC seed")->capture_default_str(),
     kGroundGroup);
  in(app->add_option("--max-refit-deg", max_refit_deg,
                     "a per-frame ground refit may leave the first plane by this much [deg]")
         ->capture_default_str(),
     kGroundGroup);
  in(app->add_option("--max-refit-shift", max_refit_shift,
                     "... and change the camera's height by this much [m]")
         ->capture_default_str(),
     kGroundGroup);
  in(app->add_option("--cluster-tolerance", cluster_tolerance,
                     "points closer than this join one cluster [m] (default 2 x voxel)"),
     kClusterGroup);
  in(app->add_option("--cluster-min-points", cluster_min_points,
                     "smaller clusters are dropped (default min-height x min-width / voxel^2)"),
     kClusterGroup);
  in(app->add_option("--cluster-max-points", cluster_max_points,
                     "larger clusters are dropped (default max-height x max-width / voxel^2)"),
     kClusterGroup);
  in(app->add_option("--min-height", min_height, "person height limit [m]")->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--max-height", max_height, "person height limit [m]")->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--min-width", min_width, "person width limit [m]")->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--max-width", max_width, "person width limit [m]")->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--heads-min-distance", person.heads_min_distance_m,
                     "two heads in one cluster are at least this far apart [m]")
         ->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--head-merge-distance", person.merge_distance_m,
                     "clusters whose heads are closer than this are one person [m]")
         ->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--head-prominence", person.head_prominence_m,
                     "height a second head must stand out by in the height map [m]")
         ->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--height-bin", height_bin,
                     "height-map cell in the ground plane [m] (default: voxel)"),
     kPersonGroup);
  in(app->add_option("--subcluster-min-points", person.min_points,
                     "a sub-cluster needs more points than this")
         ->capture_default_str(),
     kPersonGroup);
  in(app->add_flag("!--no-partial-views", partial_views,
                   "do not report people cut by the image's top edge (too near to be seen whole)"),
     kPersonGroup);
  in(app->add_option("--partial-min-height", person.partial_min_height_m,
                     "a partial view (cut by the image's top) is at least this high [m]")
         ->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--partial-max-width", person.partial_max_width_m,
                     "... and no wider than this above that height [m]")
         ->capture_default_str(),
     kPersonGroup);
  in(app->add_option("--svm", svm_path, "PCL linear SVM file (implies --classifier pcl)"),
     kHogGroup);
  in(app->add_option("--classifier", classifier, "HOG classifier: auto | opencv | pcl | none")
         ->check(CLI::IsMember({"auto", "opencv", "pcl", "none"})),
     kHogGroup);
  in(app->add_option("--min-confidence", min_confidence,
                     "HOG score a person must exceed (default: the classifier's Eq. 18 minimum, "
                     "-1.5 PCL, -0.5 OpenCV)"),
     kHogGroup);
  in(app->add_option("--hog-scales", hog_scales,
                     "window scales tried around the projected box, comma-separated (OpenCV; "
                     "default 0.85,1,1.15; 1: the person fills 75 % of the window)"),
     kHogGroup);
  in(app->add_option("--hog-search-margin", hog.search_margin,
                     "the search region is the window grown by this fraction on each side")
         ->capture_default_str(),
     kHogGroup);
  in(app->add_option("--hog-stride", hog.stride_px,
                     "window step in the search region [px of the 64 x 128 window]")
         ->capture_default_str(),
     kHogGroup);
}

bool DetectorOptions::ToConfig(PipelineConfig* config, std::string* error) const {
  PipelineConfig c;
  c.person.min_height_m = min_height;
  c.person.max_height_m = max_height;
  c.person.min_width_m = min_width;
  c.person.max_width_m = max_width;
  c.person.partial_views = partial_views;
  c.ground.max_refit_deg = max_refit_deg;
  c.ground.max_refit_shift_m = max_refit_shift;
  if (!(voxel > 0.0f) || !std::isfinite(voxel)) {
    *error = "--voxel: must be a number > 0";
    return false;
  }
  c.person.heads_min_distance_m = person.heads_min_distance_m;
  c.person.merge_distance_m = person.merge_distance_m;
  c.person.head_prominence_m = person.head_prominence_m;
  c.person.min_points = person.min_points;
  c.person.partial_min_height_m = person.partial_min_height_m;
  c.person.partial_max_width_m = person.partial_max_width_m;
  c.ground.max_tilt_deg = ground.max_tilt_deg;
  c.ground.ransac_iterations = ground.ransac_iterations;
  c.ground.seed = ground.seed;
  c.DeriveFromVoxel(voxel);
  // Given explicitly, they override what the voxel size implies.
  if (!std::isnan(ground_band)) c.ground.inlier_band_m = ground_band;
  if (ground_min_inliers != -1) c.ground.min_inliers = ground_min_inliers;
  if (!std::isnan(cluster_tolerance)) c.cluster.tolerance_m = cluster_tolerance;
  if (cluster_min_points != -1) c.cluster.min_points = cluster_min_points;
  if (cluster_max_points != -1) c.cluster.max_points = cluster_max_points;
  if (!std::isnan(height_bin)) c.person.bin_size_m = height_bin;
  c.voxel.min_depth_m = min_depth;
  c.voxel.max_depth_m = max_depth;
  c.min_confidence = min_confidence;
  if (!ground_text.empty()) {
    const auto g = ParseNumberList(ground_text, 4);
    if (!g) {
      *error = "--ground: expected four comma-separated numbers a,b,c,d, got '" + ground_text + "'";
      return false;
    }
    c.ground_coeffs = Eigen::Vector4f((*g)[0], (*g)[1], (*g)[2], (*g)[3]);
  }
  if (!intrinsics_text.empty()) {
    const auto k = ParseNumberList(intrinsics_text, 4);
    if (!k) {
      *error = "--intrinsics: expected four comma-separated numbers fx,fy,cx,cy, got '" +
               intrinsics_text + "'";
      return false;
    }
    c.intrinsics.fx = (*k)[0];
    c.intrinsics.fy = (*k)[1];
    c.intrinsics.cx = (*k)[2];
    c.intrinsics.cy = (*k)[3];
  }
  std::string kind = classifier;
  if (kind == "auto") kind = svm_path.empty() ? "opencv" : "pcl";
  c.use_hog = kind != "none";
  c.hog.kind = kind == "pcl" ? HogClassifierKind::kPcl : HogClassifierKind::kOpenCv;
  c.hog.svm_path = svm_path;
  c.hog.search_margin = hog.search_margin;
  c.hog.stride_px = hog.stride_px;
  if (!hog_scales.empty()) {
    std::vector<float> scales;
    std::stringstream ss(hog_scales);
    for (std::string item; std::getline(ss, item, ',');) {
      char* end = nullptr;
      const float v = std::strtof(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v)) {
        *error = "--hog-scales: expected comma-separated numbers > 0, got '" + hog_scales + "'";
        return false;
      }
      scales.push_back(v);
    }
    c.hog.scales = scales;
  }
  if (kind == "pcl" && svm_path.empty()) {
    *error =
        "--classifier pcl needs --svm FILE (e.g. trainedLinearSVMForPeopleDetectionWithHOG.yaml)";
    return false;
  }
  if (!c.IsValid(error)) return false;
  *config = c;
  return true;
}

}  // namespace pptrack::cli
