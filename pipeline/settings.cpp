#include "pipeline/settings.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <type_traits>

namespace pptrack {
namespace {

// ---- values as text --------------------------------------------------------------------------

template <typename T>
std::string Format(const T& v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
std::string Format(bool v) { return v ? "true" : "false"; }
template <typename T>
std::string Format(const std::optional<T>& v) {
  return v ? Format(*v) : std::string();
}

bool Parse(const std::string& text, double* v) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s, &end);
  while (end && *end == ' ') ++end;
  if (text.empty() || end == s || *end != '\0' || errno == ERANGE) return false;
  *v = x;
  return true;
}
bool Parse(const std::string& text, float* v) {
  double x = 0;
  if (!Parse(text, &x) || std::abs(x) > std::numeric_limits<float>::max()) return false;
  *v = float(x);
  return true;
}
bool Parse(const std::string& text, long long* v) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s, &end, 10);
  while (end && *end == ' ') ++end;
  if (text.empty() || end == s || *end != '\0' || errno == ERANGE) return false;
  *v = x;
  return true;
}
bool Parse(const std::string& text, int* v) {
  long long x = 0;
  if (!Parse(text, &x) || x < std::numeric_limits<int>::min() ||
      x > std::numeric_limits<int>::max())
    return false;
  *v = int(x);
  return true;
}
bool Parse(const std::string& text, std::uint32_t* v) {
  long long x = 0;
  if (!Parse(text, &x) || x < 0 || x > std::numeric_limits<std::uint32_t>::max()) return false;
  *v = std::uint32_t(x);
  return true;
}
bool Parse(const std::string& text, bool* v) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), ::tolower);
  if (t == "true" || t == "yes" || t == "on" || t == "1") return *v = true, true;
  if (t == "false" || t == "no" || t == "off" || t == "0") return *v = false, true;
  return false;
}
template <typename T>
bool Parse(const std::string& text, std::optional<T>* v) {
  T x{};
  if (!Parse(text, &x)) return false;
  *v = x;
  return true;
}

template <typename T>
const char* Expected() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  if constexpr (std::is_integral_v<T>) return "a whole number";
  return "a number";
}
template <typename T>
const char* Expected(const std::optional<T>*) {
  return Expected<T>();
}
template <typename T>
const char* Expected(const T*) {
  return Expected<T>();
}

// ---- the table ----------------------------------------------------------------------------

/// A setting held in one field of Settings, reached by `ref` (a plain number, a flag, or an
/// optional one: unset = derived).
template <typename Ref>
SettingField Value(const char* section, const char* key, const char* help, Ref ref) {
  SettingField f;
  f.section = section, f.key = key, f.help = help;
  using T = std::remove_reference_t<decltype(ref(std::declval<Settings&>()))>;
  f.flag = std::is_same_v<T, bool>;
  f.get = [ref](const Settings& s) { return Format(ref(const_cast<Settings&>(s))); };
  f.set = [ref, k = std::string(key)](Settings& s, const std::string& text, std::string* error) {
    T v{};
    if (!Parse(text, &v)) {
      *error = "'" + k + "': expected " + Expected(&v) + ", got '" + text + "'";
      return false;
    }
    ref(s) = v;
    return true;
  };
  return f;
}

/// A flag whose name says the opposite of its field ("no-appearance" → use_appearance).
template <typename Ref>
SettingField Negated(const char* section, const char* key, const char* help, Ref ref) {
  SettingField f = Value(section, key, help, ref);
  f.get = [ref](const Settings& s) { return Format(!ref(const_cast<Settings&>(s))); };
  f.set = [ref, k = std::string(key)](Settings& s, const std::string& text, std::string* error) {
    bool v = false;
    if (!Parse(text, &v)) {
      *error = "'" + k + "': expected true or false, got '" + text + "'";
      return false;
    }
    ref(s) = !v;
    return true;
  };
  return f;
}

SettingField Text(const char* section, const char* key, const char* help,
                  std::function<std::string(const Settings&)> get,
                  std::function<bool(Settings&, const std::string&, std::string*)> set) {
  SettingField f;
  f.section = section, f.key = key, f.help = help;
  f.get = std::move(get);
  f.set = std::move(set);
  return f;
}

std::vector<SettingField> MakeFields() {
  std::vector<SettingField> v;
  auto det = [](Settings& s) -> PipelineConfig& { return s.tracking.detection; };
  // run
  v.push_back(Value(
      "run", "seed", "particle filter seed",
      [](Settings & s) -> auto& { return s.tracking.tracker.seed; }));
  v.push_back(Value(
      "run", "threads",
      "1: one core (the reference); 2+: the map is inserted on a thread of its own",
      [](Settings & s) -> auto& { return s.navigation.threads; }));
  // camera
  v.push_back(Text(
      "camera", "intrinsics",
      "fx,fy,cx,cy[,width,height] [px] (default 525,525,319.5,239.5,640,480)",
      [](const Settings& s) {
        const CameraIntrinsics& k = s.tracking.detection.intrinsics;
        const CameraIntrinsics d;
        const bool size = k.width != d.width || k.height != d.height;
        if (k.fx == d.fx && k.fy == d.fy && k.cx == d.cx && k.cy == d.cy && !size)
          return std::string();
        return Format(k.fx) + "," + Format(k.fy) + "," + Format(k.cx) + "," + Format(k.cy) +
               (size ? "," + Format(k.width) + "," + Format(k.height) : std::string());
      },
      [](Settings& s, const std::string& text, std::string* error) {
        auto k = ParseNumberList(text, 6);
        if (!k) k = ParseNumberList(text, 4);
        if (!k ||
            (k->size() == 6 && ((*k)[4] != std::floor((*k)[4]) || (*k)[5] != std::floor((*k)[5]) ||
                                (*k)[4] < 1 || (*k)[5] < 1 || (*k)[4] > 8192 || (*k)[5] > 8192))) {
          *error =
              "--intrinsics: expected fx,fy,cx,cy or fx,fy,cx,cy,width,height (whole pixels, at "
              "most 8192), got '" +
              text + "'";
          return false;
        }
        CameraIntrinsics& c = s.tracking.detection.intrinsics;
        c.fx = (*k)[0], c.fy = (*k)[1], c.cx = (*k)[2], c.cy = (*k)[3];
        if (k->size() == 6) c.width = int((*k)[4]), c.height = int((*k)[5]);
        return true;
      }));
  // voxel
  v.push_back(Value(
      "voxel", "voxel",
      "voxel size [m]; also sets ground band, cluster tolerance and sizes, "
      "height-map bin",
      [](Settings & s) -> auto& { return s.tracking.detection.voxel.leaf_size_m; }));
  v.push_back(Value(
      "voxel", "min-depth", "range crop: nearest z kept [m]", [det](Settings & s) -> auto& {
        return det(s).voxel.min_depth_m;
      }));
  v.push_back(Value(
      "voxel", "max-depth", "range crop: farthest z kept [m]", [det](Settings & s) -> auto& {
        return det(s).voxel.max_depth_m;
      }));
  // ground
  v.push_back(Text(
      "ground", "ground", "ground plane a,b,c,d in the camera frame (any sign); default: automatic",
      [](const Settings& s) {
        const auto& g = s.tracking.detection.ground_coeffs;
        if (!g) return std::string();
        return Format((*g)[0]) + "," + Format((*g)[1]) + "," + Format((*g)[2]) + "," +
               Format((*g)[3]);
      },
      [](Settings& s, const std::string& text, std::string* error) {
        const auto g = ParseNumberList(text, 4);
        if (!g) {
          *error = "--ground: expected four comma-separated numbers a,b,c,d, got '" + text + "'";
          return false;
        }
        s.tracking.detection.ground_coeffs = Eigen::Vector4f((*g)[0], (*g)[1], (*g)[2], (*g)[3]);
        return true;
      }));
  v.push_back(Text(
      "ground", "camera-up",
      "up in the camera frame (x right, y down, z ahead) for the automatic plane's tilt prior, "
      "e.g. gravity from an IMU; default: the pose's world z when frames have one, else -y",
      [](const Settings& s) {
        const auto& u = s.tracking.detection.camera_up;
        if (!u) return std::string();
        return Format((*u)[0]) + "," + Format((*u)[1]) + "," + Format((*u)[2]);
      },
      [](Settings& s, const std::string& text, std::string* error) {
        const auto u = ParseNumberList(text, 3);
        if (!u) {
          *error = "--camera-up: expected three comma-separated numbers x,y,z, got '" + text + "'";
          return false;
        }
        s.tracking.detection.camera_up = Eigen::Vector3f((*u)[0], (*u)[1], (*u)[2]);
        return true;
      }));
  v.push_back(Value(
      "ground", "ground-band", "points this close to the plane are ground [m] (default 2 x voxel)",
      [det](Settings & s) -> auto& { return det(s).given.ground_band_m; }));
  v.push_back(Value(
      "ground", "ground-min-inliers",
      "a plane needs this many inliers, else the previous is kept (default 300 x "
      "0.06 / voxel)",
      [det](Settings & s) -> auto& { return det(s).given.ground_min_inliers; }));
  v.push_back(Value(
      "ground", "ground-max-tilt",
      "the automatic plane's normal lies within this of the camera's up [deg]",
      [det](Settings & s) -> auto& { return det(s).ground.max_tilt_deg; }));
  v.push_back(Value(
      "ground", "ground-pitched-max-tilt",
      "with no pose and no --camera-up, when no plane is within --ground-max-tilt: a second "
      "search for a camera pitched down up to this, rolled at most 20 deg, its floor with nothing "
      "under it [deg]; 0: none",
      [det](Settings & s) -> auto& { return det(s).ground.pitched_max_tilt_deg; }));
  v.push_back(Value(
      "ground", "ground-iterations",
      "RANSAC plane hypotheses of the automatic estimate (up to 10x, at most 10000 more, while "
      "none has nothing under it)",
      [det](Settings & s) -> auto& { return det(s).ground.ransac_iterations; }));
  v.push_back(Value(
      "ground", "ground-seed",
      "RANSAC seed", [det](Settings & s) -> auto& { return det(s).ground.seed; }));
  v.push_back(Value(
      "ground", "max-refit-deg",
      "a per-frame ground refit may leave the first plane by this much [deg]",
      [det](Settings & s) -> auto& { return det(s).ground.max_refit_deg; }));
  v.push_back(Value(
      "ground", "max-refit-shift",
      "... and change the camera's height by this much [m]", [det](Settings & s) -> auto& {
        return det(s).ground.max_refit_shift_m;
      }));
  // clustering
  v.push_back(Value(
      "clustering", "cluster-tolerance",
      "points closer than this join one cluster [m] (default 2 x voxel)",
      [det](Settings & s) -> auto& { return det(s).given.cluster_tolerance_m; }));
  v.push_back(Value(
      "clustering", "cluster-min-points",
      "smaller clusters are dropped (default min-height x min-width / voxel^2)",
      [det](Settings & s) -> auto& { return det(s).given.cluster_min_points; }));
  v.push_back(Value(
      "clustering", "cluster-max-points",
      "larger clusters are dropped (default max-height x max-width / voxel^2)",
      [det](Settings & s) -> auto& { return det(s).given.cluster_max_points; }));
  // person
  auto person = [det](Settings& s) -> SubclusterConfig& { return det(s).person; };
  v.push_back(Value(
      "person", "min-height", "person height limit [m]", [person](Settings & s) -> auto& {
        return person(s).min_height_m;
      }));
  v.push_back(Value(
      "person", "max-height", "person height limit [m]", [person](Settings & s) -> auto& {
        return person(s).max_height_m;
      }));
  v.push_back(Value(
      "person", "min-width",
      "person width limit [m]", [person](Settings & s) -> auto& { return person(s).min_width_m; }));
  v.push_back(Value(
      "person", "max-width",
      "person width limit [m]", [person](Settings & s) -> auto& { return person(s).max_width_m; }));
  v.push_back(Value(
      "person", "heads-min-distance",
      "two heads in one cluster are at least this far apart [m]", [person](Settings & s) -> auto& {
        return person(s).heads_min_distance_m;
      }));
  v.push_back(Value(
      "person", "head-merge-distance",
      "clusters whose heads are closer than this are one person [m]",
      [person](Settings & s) -> auto& { return person(s).merge_distance_m; }));
  v.push_back(Value(
      "person", "head-prominence", "height a second head must stand out by in the height map [m]",
      [person](Settings & s) -> auto& { return person(s).head_prominence_m; }));
  v.push_back(Value(
      "person", "height-bin",
      "height-map cell in the ground plane [m] (default: voxel)", [det](Settings & s) -> auto& {
        return det(s).given.height_bin_m;
      }));
  v.push_back(Value(
      "person", "subcluster-min-points",
      "a sub-cluster needs more points than this", [person](Settings & s) -> auto& {
        return person(s).min_points;
      }));
  v.push_back(Negated(
      "person", "no-partial-views",
      "do not report people cut by the image's top edge (too near to be seen whole)",
      [person](Settings & s) -> auto& { return person(s).partial_views; }));
  v.push_back(Value(
      "person", "partial-min-height",
      "a partial view (cut by the image's top) is at least this high [m]",
      [person](Settings & s) -> auto& { return person(s).partial_min_height_m; }));
  v.push_back(Value(
      "person", "partial-max-width",
      "... and no wider than this above that height [m]", [person](Settings & s) -> auto& {
        return person(s).partial_max_width_m;
      }));
  v.push_back(Value(
      "person", "low-min-height",
      "a cluster seen whole, lower than --min-height but this high (crouching, bent over, a "
      "child), is a person when HOG scores it --low-min-confidence or it has a standing person's "
      "profile [m]; --min-height or more: none",
      [person](Settings & s) -> auto& { return person(s).low_min_height_m; }));
  // hog
  v.push_back(Text(
      "hog", "svm", "PCL linear SVM file (implies --classifier pcl)",
      [](const Settings& s) { return s.tracking.detection.hog.svm_path; },
      [](Settings& s, const std::string& text, std::string*) {
        s.tracking.detection.hog.svm_path = text;
        return true;
      }));
  v.push_back(Text(
      "hog", "classifier",
      "HOG classifier: auto (pptrack, or pcl with --svm) | pptrack (pptrack's HOG, OpenCV's "
      "Dalal-Triggs SVM: OpenCV's scores, faster) | opencv (OpenCV's HOGDescriptor) | pcl | none",
      [](const Settings& s) { return s.classifier; },
      [](Settings& s, const std::string& text, std::string* error) {
        if (text != "auto" && text != "pptrack" && text != "opencv" && text != "pcl" &&
            text != "none") {
          *error = "--classifier: auto, pptrack, opencv, pcl or none, not '" + text + "'";
          return false;
        }
        s.classifier = text;
        return true;
      }));
  v.push_back(Text(
      "hog", "min-confidence",
      "HOG score a person must exceed (default: the classifier's Eq. 18 minimum, -1.5 PCL, -0.5 "
      "OpenCV)",
      [](const Settings& s) {
        const double c = s.tracking.detection.min_confidence;
        return std::isnan(c) ? std::string() : Format(c);
      },
      [](Settings& s, const std::string& text, std::string* error) {
        double c = 0;
        if (!Parse(text, &c)) {
          *error = "'min-confidence': expected a number, got '" + text + "'";
          return false;
        }
        s.tracking.detection.min_confidence = c;
        return true;
      }));
  v.push_back(Value(
      "hog", "low-min-confidence",
      "HOG score a low candidate (--low-min-height) without a standing person's profile must "
      "reach: the SVM's own boundary",
      [](Settings & s) -> auto& { return s.tracking.detection.low_min_confidence; }));
  v.push_back(Text(
      "hog", "hog-scales",
      "window scales tried around the projected box, comma-separated (pptrack, opencv; default "
      "0.85,1,1.15; 1: the person fills 75 % of the window)",
      [](const Settings& s) {
        const auto& sc = s.tracking.detection.hog.scales;
        if (sc == HogConfig{}.scales) return std::string();
        std::string t;
        for (float x : sc) t += (t.empty() ? "" : ",") + Format(x);
        return t;
      },
      [](Settings& s, const std::string& text, std::string* error) {
        const auto sc = ParseNumberList(text, 0);
        if (!sc || std::any_of(sc->begin(), sc->end(), [](float x) { return !(x > 0); })) {
          *error = "--hog-scales: expected comma-separated numbers > 0, got '" + text + "'";
          return false;
        }
        s.tracking.detection.hog.scales = *sc;
        return true;
      }));
  v.push_back(Value(
      "hog", "hog-search-margin",
      "the search region is the window grown by this fraction on each side",
      [det](Settings & s) -> auto& { return det(s).hog.search_margin; }));
  v.push_back(Value(
      "hog", "hog-stride",
      "window step in the search region [px of the 64 x 128 window; a multiple of 8 with the "
      "pptrack classifier]",
      [det](Settings & s) -> auto& { return det(s).hog.stride_px; }));
  // tracker
  auto tr = [](Settings& s) -> TrackerConfig& { return s.tracking.tracker; };
  v.push_back(Text(
      "tracker", "target", "track id of the target (default: the first confirmed)",
      [](const Settings& s) {
        const int t = s.tracking.tracker.target_id;
        return t < 0 ? std::string() : Format(t);
      },
      [](Settings& s, const std::string& text, std::string* error) {
        int t = 0;
        if (!Parse(text, &t)) {
          *error = "'target': expected a whole number, got '" + text + "'";
          return false;
        }
        s.tracking.tracker.target_id = t;
        return true;
      }));
  v.push_back(Value(
      "tracker", "particles",
      "particles per person", [tr](Settings & s) -> auto& { return tr(s).filter.particles; }));
  v.push_back(Value(
      "tracker", "gamma",
      "Eq. 20 weight of motion", [tr](Settings & s) -> auto& { return tr(s).gamma; }));
  v.push_back(Value(
      "tracker", "alpha",
      "Eq. 20 weight of colour", [tr](Settings & s) -> auto& { return tr(s).alpha; }));
  v.push_back(Value(
      "tracker", "beta",
      "Eq. 20 weight of HOG", [tr](Settings & s) -> auto& { return tr(s).beta; }));
  v.push_back(Value(
      "tracker", "gate",
      "Mahalanobis gate (chi2, 2 dof)", [tr](Settings & s) -> auto& { return tr(s).gate_chi2; }));
  v.push_back(Value(
      "tracker", "body-sigma",
      "sigma_b added to Eq. 7 [m]", [tr](Settings & s) -> auto& { return tr(s).body_sigma_m; }));
  v.push_back(Negated(
      "tracker", "no-low-confidence",
      "do not give the candidates HOG rejected to the tracker's second matching stage (ByteTrack)",
      [](Settings & s) -> auto& { return s.tracking.track_rejected; }));
  v.push_back(Value(
      "tracker", "body-offset",
      "a body's centre lies this far beyond its visible side, along the ray [m]",
      [](Settings & s) -> auto& { return s.tracking.body_offset_m; }));
  v.push_back(Value(
      "tracker", "confirm-hits",
      "tentative -> confirmed after this many hits", [tr](Settings & s) -> auto& {
        return tr(s).confirm_hits;
      }));
  v.push_back(Value(
      "tracker", "confirm-window",
      "... within this many frames", [tr](Settings & s) -> auto& { return tr(s).confirm_window; }));
  v.push_back(Value(
      "tracker", "lost-after",
      "unseen (not occluded) this long: lost [s]", [tr](Settings & s) -> auto& {
        return tr(s).lost_after_s;
      }));
  v.push_back(Value(
      "tracker", "reid-speed",
      "a person walks at most this fast: how far from an occluded, lost or coasting track a new "
      "one can be that person back [m/s]",
      [tr](Settings & s) -> auto& { return tr(s).reid_speed_mps; }));
  v.push_back(Negated(
      "tracker", "no-reid-tentative",
      "only a track confirmed this frame can be an occluded, lost or coasting one back; by default "
      "so can a tentative one seen in --confirm-hits frames (a person HOG rejects on coming out)",
      [tr](Settings & s) -> auto& { return tr(s).reid_tentative; }));
  v.push_back(Value(
      "tracker", "weak-birth-hits",
      "a candidate HOG rejected starts a track, confirmed after this many frames in a row in "
      "which it walks --weak-birth-travel; 0: rejected candidates start nothing",
      [tr](Settings & s) -> auto& { return tr(s).weak_birth_hits; }));
  v.push_back(Value(
      "tracker", "weak-birth-travel",
      "... this far from where it started (static clutter of a person's size stays put) [m]",
      [tr](Settings & s) -> auto& { return tr(s).weak_birth_travel_m; }));
  v.push_back(Value(
      "tracker", "weak-birth-window",
      "... within this time, counted afresh after it (odometry's slow drift never adds up to it) "
      "[s]",
      [tr](Settings & s) -> auto& { return tr(s).weak_birth_window_s; }));
  v.push_back(Negated(
      "tracker", "no-weak-birth-profile",
      "a rejected candidate must walk to become a track, even with a standing person's profile in "
      "depth (head narrower than shoulders, legs seen) in all those frames",
      [tr](Settings & s) -> auto& { return tr(s).weak_birth_profile; }));
  v.push_back(Negated(
      "tracker", "no-partial-births",
      "a partial view (cut by the image border) nobody took starts no track; by default it starts "
      "one that is confirmed as a rejected candidate is, by walking",
      [tr](Settings & s) -> auto& { return tr(s).partial_births; }));
  v.push_back(Value(
      "tracker", "occluded-for-at-most",
      "occluded and unseen this long: lost (its prediction has drifted) [s]",
      [tr](Settings & s) -> auto& { return tr(s).occluded_max_s; }));
  v.push_back(Value(
      "tracker", "report-hidden",
      "an occluded track is reported as a person (tracks_mot.csv, bench MOT) while unseen at most "
      "this long [s]",
      [tr](Settings & s) -> auto& { return tr(s).report_hidden_s; }));
  v.push_back(Value(
      "tracker", "delete-after",
      "others unseen this long: deleted [s]", [tr](Settings & s) -> auto& {
        return tr(s).delete_after_s;
      }));
  v.push_back(Value(
      "tracker", "forget-target-after",
      "the target lost this long: deleted [s]", [tr](Settings & s) -> auto& {
        return tr(s).target_forget_s;
      }));
  v.push_back(Value(
      "tracker", "merge-distance",
      "two live tracks this close with similar colour are one person [m]; 0: off",
      [tr](Settings & s) -> auto& { return tr(s).merge_distance_m; }));
  v.push_back(Value(
      "tracker", "weak-separation",
      "a weak (HOG-rejected or partial) detection this close to a confirmed one is part of that "
      "person and left out [m]",
      [tr](Settings & s) -> auto& { return tr(s).weak_separation_m; }));
  v.push_back(Value(
      "tracker", "alert-after",
      "target lost this long: search failed, alert [s]", [tr](Settings & s) -> auto& {
        return tr(s).search_alert_s;
      }));
  v.push_back(Value(
      "tracker", "sigma-accel",
      "Eqs. 3-4: sigma of the constant-velocity model's acceleration [m/s^2]",
      [tr](Settings & s) -> auto& { return tr(s).filter.sigma_accel; }));
  v.push_back(Value(
      "tracker", "init-speed-sigma",
      "spread of a new track's initial velocity [m/s]", [tr](Settings & s) -> auto& {
        return tr(s).filter.init_speed_sigma;
      }));
  v.push_back(Value(
      "tracker", "model-rate",
      "colour model adaptation per confident match (0: fixed model)", [tr](Settings & s) -> auto& {
        return tr(s).model_rate;
      }));
  v.push_back(Value(
      "tracker", "model-min-rho",
      "adapt the colour model only when rho_color is at least this", [tr](Settings & s) -> auto& {
        return tr(s).model_min_rho;
      }));
  v.push_back(Value(
      "tracker", "recover-max-color-distance",
      "a lost track takes back only a detection this similar in colour "
      "(Bhattacharyya distance) ...",
      [tr](Settings & s) -> auto& { return tr(s).recover_max_color_distance; }));
  v.push_back(Value(
      "tracker", "recover-min-rho-hog",
      "... that looks like a person at least this much (rho_HOG, Eq. 18)",
      [tr](Settings & s) -> auto& { return tr(s).recover_min_rho_hog; }));
  v.push_back(Negated(
      "tracker", "no-appearance",
      "motion only (alpha = beta = 0), the paper's particle-filter baseline",
      [tr](Settings & s) -> auto& { return tr(s).use_appearance; }));
  // map
  auto nav = [](Settings& s) -> NavigationConfig& { return s.navigation; };
  v.push_back(Value(
      "map", "map-every", "every n-th frame goes into the map", [nav](Settings & s) -> auto& {
        return nav(s).map_every;
      }));
  v.push_back(Negated(
      "map", "map-at-once",
      "insert a map frame whole, not spread over the frames until the next one",
      [nav](Settings & s) -> auto& { return nav(s).map_spread; }));
  v.push_back(Value(
      "map", "map-resolution",
      "octree leaf [m]", [nav](Settings & s) -> auto& { return nav(s).map.resolution_m; }));
  v.push_back(Value(
      "map", "max-range", "rays beyond this mark nothing [m]", [nav](Settings & s) -> auto& {
        return nav(s).map.max_range_m;
      }));
  v.push_back(Value(
      "map", "robot-radius", "obstacle inflation [m]", [nav](Settings & s) -> auto& {
        return nav(s).traversability.robot_radius_m;
      }));
  v.push_back(Value(
      "map", "robot-height", "obstacles below this height [m]", [nav](Settings & s) -> auto& {
        return nav(s).map.robot_height_m;
      }));
  v.push_back(Value(
      "map", "unknown-free", "unknown cells are traversable", [nav](Settings & s) -> auto& {
        return nav(s).traversability.unknown_traversable;
      }));
  v.push_back(Value(
      "map", "clearance",
      "paths keep this much clear of inflated obstacles [m]", [nav](Settings & s) -> auto& {
        return nav(s).traversability.clearance_m;
      }));
  v.push_back(Value(
      "map", "floor-margin",
      "obstacles start this far above the floor [m]", [nav](Settings & s) -> auto& {
        return nav(s).map.floor_margin_m;
      }));
  v.push_back(Value(
      "map", "person-radius", "points this close to a tracked person stay out of the map [m]",
      [nav](Settings & s) -> auto& { return nav(s).map.person_radius_m; }));
  v.push_back(Value(
      "map", "replan-every",
      "search / go-to paths are planned again this often [frames]", [nav](Settings & s) -> auto& {
        return nav(s).replan_every;
      }));
  v.push_back(Value(
      "map", "search-view-distance",
      "a search point is looked at from this far, not driven to [m]", [nav](Settings & s) -> auto& {
        return nav(s).search_view_distance_m;
      }));
  // control
  auto ctl = [](Settings& s) -> ControlConfig& { return s.navigation.control; };
  v.push_back(Value(
      "control", "follow-distance", "kept from the target [m]", [ctl](Settings & s) -> auto& {
        return ctl(s).follow_distance_m;
      }));
  v.push_back(Value(
      "control", "action-frames",
      "alpha: frames that must agree before a turn / move changes", [ctl](Settings & s) -> auto& {
        return ctl(s).action_frames;
      }));
  v.push_back(Value(
      "control", "v-max",
      "forward speed limit [m/s]", [ctl](Settings & s) -> auto& { return ctl(s).v_max; }));
  v.push_back(Value(
      "control", "w-max",
      "turn rate limit [rad/s]", [ctl](Settings & s) -> auto& { return ctl(s).w_max; }));
  v.push_back(Value(
      "control", "a-max",
      "linear acceleration limit [m/s^2]", [ctl](Settings & s) -> auto& { return ctl(s).a_max; }));
  v.push_back(Value(
      "control", "dw-max", "angular acceleration limit [rad/s^2]", [ctl](Settings & s) -> auto& {
        return ctl(s).dw_max;
      }));
  v.push_back(Value(
      "control", "k-v",
      "proportional gain on the distance error [1/s]", [ctl](Settings & s) -> auto& {
        return ctl(s).k_v;
      }));
  v.push_back(Value(
      "control", "k-w", "proportional gain on the bearing [1/s]", [ctl](Settings & s) -> auto& {
        return ctl(s).k_w;
      }));
  v.push_back(Value(
      "control", "turn-deadband",
      "a bearing below this judges 'no turn' [rad]", [ctl](Settings & s) -> auto& {
        return ctl(s).turn_deadband_rad;
      }));
  v.push_back(Value(
      "control", "move-deadband",
      "a distance error below this judges 'no move' [m]", [ctl](Settings & s) -> auto& {
        return ctl(s).move_deadband_m;
      }));
  v.push_back(Value(
      "control", "turn-in-place",
      "a waypoint further off than this: turn before moving [rad]", [ctl](Settings & s) -> auto& {
        return ctl(s).turn_in_place_rad;
      }));
  v.push_back(Value(
      "control", "lookahead",
      "driving a path: steer at the point this far along it [m]", [ctl](Settings & s) -> auto& {
        return ctl(s).lookahead_m;
      }));
  v.push_back(Value(
      "control", "goal-reached",
      "a path's goal counts as reached this close [m]", [ctl](Settings & s) -> auto& {
        return ctl(s).goal_reached_m;
      }));
  return v;
}

}  // namespace

std::optional<std::vector<float>> ParseNumberList(const std::string& text, std::size_t count) {
  std::vector<float> values;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    float v = 0;
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    if (!Parse(item, &v) || !std::isfinite(v)) return std::nullopt;
    values.push_back(v);
  }
  if (values.empty() || (count && values.size() != count) || (!text.empty() && text.back() == ','))
    return std::nullopt;
  return values;
}

bool Settings::Resolve(TrackingConfig* out, std::string* error) const {
  const float voxel_m = tracking.detection.voxel.leaf_size_m;
  if (!(voxel_m > 0.0f) || !std::isfinite(voxel_m)) {
    *error = "--voxel: must be a number > 0";
    return false;
  }
  TrackingConfig t = tracking;
  PipelineConfig& c = t.detection;
  c.DeriveFromVoxel(voxel_m);
  std::string kind = classifier;
  if (kind == "auto") kind = c.hog.svm_path.empty() ? "pptrack" : "pcl";
  if (kind != "pptrack" && kind != "opencv" && kind != "pcl" && kind != "none") {
    *error = "--classifier: auto, pptrack, opencv, pcl or none, not '" + classifier + "'";
    return false;
  }
  c.use_hog = kind != "none";
  c.hog.kind = kind == "pcl"      ? HogClassifierKind::kPcl
               : kind == "opencv" ? HogClassifierKind::kOpenCv
                                  : HogClassifierKind::kPptrack;
  if (kind == "pcl" && c.hog.svm_path.empty()) {
    *error =
        "--classifier pcl needs --svm FILE (e.g. trainedLinearSVMForPeopleDetectionWithHOG.yaml)";
    return false;
  }
  if ((kind == "opencv" || kind == "pptrack") && !c.hog.svm_path.empty()) {
    *error = "--svm is PCL's classifier: with --classifier " + kind +
             " it would go unused (drop --svm, or --classifier pcl)";
    return false;
  }
  if (!c.IsValid(error)) {
    // When the same settings hold at the default voxel size, the leaf is what broke them.
    PipelineConfig at_default = c;
    at_default.DeriveFromVoxel(PipelineConfig{}.voxel.leaf_size_m);
    std::string other;
    if (at_default.IsValid(&other))
      *error = "--voxel " + Format(voxel_m) + ": " + *error +
               ", a setting the voxel size derives (give a smaller --voxel, or the setting itself)";
    return false;
  }
  *out = t;
  return true;
}

const std::vector<SettingField>& SettingFields() {
  static const std::vector<SettingField> kFields = MakeFields();
  return kFields;
}

const SettingField* FindSetting(const std::string& key) {
  for (const SettingField& f : SettingFields())
    if (f.key == key) return &f;
  return nullptr;
}

const std::vector<std::string>& SettingSections() {
  static const std::vector<std::string> kOrder = {"run",        "camera",  "voxel", "ground",
                                                  "clustering", "person",  "hog",   "tracker",
                                                  "map",        "control", "output"};
  return kOrder;
}

namespace {

bool Flatten(const YAML::Node& map, const std::string& path, std::vector<ConfigEntry>* entries,
             std::string* error) {
  const auto& sections = SettingSections();
  std::map<std::string, int> seen;  // YAML keeps both of a key given twice: refused here
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    const int line = kv.first.Mark().line + 1;
    if (const auto [at, fresh] = seen.emplace(key, line); !fresh) {
      *error = path + ":" + std::to_string(line) + ": '" + key + "' given twice (also at line " +
               std::to_string(at->second) + ")";
      return false;
    }
    if (v.IsMap()) {  // a section: its keys are settings too
      if (!Flatten(v, path, entries, error)) return false;
      continue;
    }
    if (v.IsNull() && !FindSetting(key) &&
        std::find(sections.begin(), sections.end(), key) != sections.end())
      continue;  // a section whose settings are all left at their defaults (commented out)
    ConfigEntry e;
    e.key = key;
    e.line = line;
    if (v.IsSequence()) {  // lists are comma-separated on the command line
      for (const auto& item : v) e.value += (e.value.empty() ? "" : ",") + item.as<std::string>();
      e.is_scalar = false;
    } else if (v.IsScalar()) {
      e.value = v.as<std::string>();
    } else {
      *error = path + ":" + std::to_string(line) + ": '" + key + "' has no value";
      return false;
    }
    entries->push_back(e);
  }
  return true;
}

}  // namespace

bool ReadConfigEntries(const std::string& path, std::vector<ConfigEntry>* entries,
                       std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = "the config file '" + path + "' is a folder";
    return false;
  }
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open the config file '" + path + "'";
    return false;
  }
  try {
    const YAML::Node root = YAML::Load(in);
    if (root.IsNull()) return true;  // an empty file changes nothing
    if (!root.IsMap()) {
      *error = path + ": a config file is a map of setting: value";
      return false;
    }
    if (!Flatten(root, path, entries, error)) return false;
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  } catch (const std::exception& e) {  // the stream failed while YAML read it
    *error = "cannot read the config file '" + path + "' (" + e.what() + ")";
    return false;
  }
  // One setting in two sections is as ambiguous as twice in one.
  std::map<std::string, int> first;
  for (const ConfigEntry& e : *entries)
    if (const auto [at, fresh] = first.emplace(e.key, e.line); !fresh) {
      *error = path + ":" + std::to_string(e.line) + ": '" + e.key +
               "' given twice (also at line " + std::to_string(at->second) + ")";
      return false;
    }
  return true;
}

bool ApplyConfigEntries(const std::string& path, const std::vector<ConfigEntry>& entries,
                        Settings* settings, std::vector<ConfigEntry>* rest, std::string* error) {
  for (const ConfigEntry& e : entries) {
    const SettingField* f = FindSetting(e.key);
    if (!f) {
      rest->push_back(e);
      continue;
    }
    std::string why;
    if (!f->set(*settings, e.value, &why)) {
      *error = path + ":" + std::to_string(e.line) + ": " + why;
      return false;
    }
  }
  return true;
}

bool LoadSettingsFile(const std::string& path, Settings* settings, std::string* error) {
  std::vector<ConfigEntry> entries, rest;
  if (!ReadConfigEntries(path, &entries, error) ||
      !ApplyConfigEntries(path, entries, settings, &rest, error))
    return false;
  if (!rest.empty()) {
    *error = path + ":" + std::to_string(rest[0].line) + ": unknown key '" + rest[0].key +
             "' (no setting of pptrack; `pptrack config dump` lists them)";
    return false;
  }
  return true;
}

}  // namespace pptrack
