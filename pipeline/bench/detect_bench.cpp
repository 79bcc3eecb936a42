#include "pipeline/bench/detect_bench.hpp"

#include <sys/resource.h>

#include <chrono>

#include "pipeline/stats.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {

bool MeasureDetectors(const Frame& frame, PeopleDetector& detector, PclReferenceDetector& reference,
                      int repeats, DetectBenchFigures* figures, std::string* error) {
  using Clock = std::chrono::steady_clock;
  const auto& ground = detector.config().ground_coeffs;
  if (!ground) {
    *error = "the detector's config has no ground plane to give PCL's app";
    return false;
  }
  std::vector<double> t_img, t_vox, t_gnd, t_clu, t_sub, t_hog, t_ours, t_pcl;
  DetectBenchFigures& f = *figures;
  for (int k = 0; k < repeats; ++k) {
    // pptrack: colour image (PCL's app extracts it inside compute) + detection.
    detector.ResetGround();
    auto t0 = Clock::now();
    Frame copy = frame;
    copy.image = ImageFromCloud(*frame.cloud, frame.intrinsics);
    const double img_ms = MsSince(t0);
    f.result = detector.Detect(copy);
    const StageTimes& s = f.result.times;
    t_img.push_back(img_ms);
    t_vox.push_back(s.voxel_ms);
    t_gnd.push_back(s.ground_ms);
    t_clu.push_back(s.cluster_ms);
    t_sub.push_back(s.subcluster_ms);
    t_hog.push_back(s.hog_ms);
    t_ours.push_back(img_ms + s.total_ms);

    t0 = Clock::now();
    reference.Detect(frame.cloud, *ground, &f.theirs);
    t_pcl.push_back(MsSince(t0));
  }
  f.image = Median(t_img), f.voxel = Median(t_vox), f.ground = Median(t_gnd);
  f.cluster = Median(t_clu), f.subcluster = Median(t_sub), f.hog = Median(t_hog);
  f.ours = Median(t_ours), f.pcl = Median(t_pcl);
  return true;
}

int CountMatchedFeet(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b,
                     double tol) {
  std::vector<char> used(b.size(), 0);
  int matched = 0;
  for (const auto& p : a) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (!used[j] && (p - b[j]).norm() <= tol) {
        used[j] = 1;
        ++matched;
        break;
      }
    }
  }
  return matched;
}

double PeakResidentMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace pptrack
