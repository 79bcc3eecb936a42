#include "tools/cli_common.hpp"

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
  app->add_option("--svm", svm_path, "PCL linear SVM file (implies --classifier pcl)");
  app->add_option("--classifier", classifier, "HOG classifier: auto | opencv | pcl | none")
      ->check(CLI::IsMember({"auto", "opencv", "pcl", "none"}));
  app->add_option("--ground", ground_text,
                  "ground plane a,b,c,d in the camera frame (any sign); default: automatic");
  app->add_option("--intrinsics", intrinsics_text,
                  "fx,fy,cx,cy [px] (default 525,525,319.5,239.5)");
  app->add_option("--voxel", voxel, "voxel size [m]; also sets ground band, cluster tolerance")
      ->capture_default_str();
  app->add_option("--min-depth", min_depth, "range crop: nearest z kept [m]")
      ->capture_default_str();
  app->add_option("--max-depth", max_depth, "range crop: farthest z kept [m]")
      ->capture_default_str();
  app->add_option("--min-height", min_height, "person height limit [m]")->capture_default_str();
  app->add_option("--max-height", max_height, "person height limit [m]")->capture_default_str();
  app->add_option("--min-width", min_width, "person width limit [m]")->capture_default_str();
  app->add_option("--max-width", max_width, "person width limit [m]")->capture_default_str();
  app->add_flag("!--no-partial-views", partial_views,
                "do not report people cut by the image's top edge (too near to be seen whole)");
  app->add_option("--max-refit-deg", max_refit_deg,
                  "a per-frame ground refit may leave the first plane by this much [deg]")
      ->capture_default_str();
  app->add_option("--max-refit-shift", max_refit_shift,
                  "... and change the camera's height by this much [m]")
      ->capture_default_str();
  app->add_option("--min-confidence", min_confidence,
                  "HOG score a person must exceed (default: the classifier's Eq. 18 minimum, "
                  "-1.5 PCL, -0.5 OpenCV)");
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
  c.DeriveFromVoxel(voxel);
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
