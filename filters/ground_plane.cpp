#include "filters/ground_plane.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "filters/validate.hpp"

namespace pptrack {
namespace {

constexpr float kPi = 3.14159265358979f;

/// Least-squares plane through the points (smallest eigenvector of their covariance), as
/// pcl::SampleConsensusModelPlane::optimizeModelCoefficients; oriented like `orient`.
bool FitPlane(const Cloud& cloud, const std::vector<int>& idx, const GroundPlane& orient,
              GroundPlane* out) {
  if (idx.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : idx) mean += cloud[i].getVector3fMap().cast<double>();
  mean /= double(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : idx) {
    const Eigen::Vector3d d = cloud[i].getVector3fMap().cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(orient.Normal().cast<double>()) < 0) n = -n;
  Eigen::Vector4f abcd;
  abcd << n.cast<float>(), float(-n.dot(mean));
  return GroundPlane::FromCoefficients(abcd, out);
}

std::vector<int> InlierIndices(const Cloud& cloud, const GroundPlane& plane, float band) {
  std::vector<int> idx;
  for (int i = 0; i < int(cloud.size()); ++i) {
    if (std::fabs(plane.HeightOf(cloud[i].getVector3fMap())) <= band) idx.push_back(i);
  }
  return idx;
}

}  // namespace

bool GroundPlane::FromCoefficients(const Eigen::Vector4f& abcd, GroundPlane* plane) {
  if (!abcd.allFinite()) return false;
  const float norm = abcd.head<3>().norm();
  if (!(norm > 1e-9f)) return false;
  Eigen::Vector4f c = abcd / norm;
  if (c[3] < 0) c = -c;  // the camera origin (height d) is above the floor
  plane->coeffs = c;
  return true;
}

bool GroundConfig::IsValid(std::string* error) const {
  if (!(inlier_band_m > 0.0f)) return Violation(error, "ground inlier_band_m > 0");
  if (!(max_tilt_deg > 0.0f && max_tilt_deg <= 90.0f))
    return Violation(error, "0 < ground max_tilt_deg <= 90");
  if (!(max_roll_deg > 0.0f && max_roll_deg <= 90.0f))
    return Violation(error, "0 < ground max_roll_deg <= 90");
  if (!(pitched_max_tilt_deg >= 0.0f && pitched_max_tilt_deg <= 89.0f))
    return Violation(error, "0 <= ground pitched_max_tilt_deg <= 89");
  if (!(pitched_max_roll_deg > 0.0f && pitched_max_roll_deg <= 90.0f))
    return Violation(error, "0 < ground pitched_max_roll_deg <= 90");
  // A frame's search stays well under a second (2·10^9 took 39 s, deaf to a stop).
  if (ransac_iterations < 1 || ransac_iterations > 100000)
    return Violation(error, "1 <= ground ransac_iterations <= 100000");
  if (min_inliers < 3) return Violation(error, "ground min_inliers >= 3");
  if (!(camera_up.norm() > 0.0f)) return Violation(error, "ground camera_up != 0");
  if (!(max_refit_deg > 0.0f && max_refit_deg <= 90.0f))
    return Violation(error, "0 < ground max_refit_deg <= 90");
  if (!(max_refit_shift_m > 0.0f)) return Violation(error, "ground max_refit_shift_m > 0");
  return true;
}

GroundEstimate EstimateGroundRansac(const Cloud& cloud, const GroundConfig& config) {
  GroundEstimate best;
  const int n = int(cloud.size());
  if (n < config.min_inliers) return best;
  const Eigen::Vector3f up = config.camera_up.normalized();
  const float cos_max_tilt = std::cos(config.max_tilt_deg * kPi / 180.0f);
  const float sin_max_roll =
      config.max_roll_deg < 90.0f ? std::sin(config.max_roll_deg * kPi / 180.0f) : 1.0f;
  std::mt19937 rng(config.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Eigen::Vector3f best_centroid = Eigen::Vector3f::Zero();  // of the best hypothesis' inliers
  bool best_floor_like = false;

  // A floor has nothing under it: a hypothesis with more than a tenth of its inlier count lying
  // well below it (2 bands) cuts through the room (a diagonal through floor, table top and sofa
  // seat in a cluttered room outnumbers a floor seen as a strip at the image's bottom). Such a
  // plane loses to any floor-like one; while none has been drawn, up to 10x the hypotheses are
  // tried (a floor of a tenth of the points is drawn with p ~ 1e-3 per triple).
  const int max_iterations = config.MaxRansacIterations();
  for (int it = 0; it < max_iterations; ++it) {
    if (it >= config.ransac_iterations && best_floor_like) break;
    const Eigen::Vector3f a = cloud[pick(rng)].getVector3fMap();
    const Eigen::Vector3f b = cloud[pick(rng)].getVector3fMap();
    const Eigen::Vector3f c = cloud[pick(rng)].getVector3fMap();
    Eigen::Vector3f normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-6f) continue;
    normal.normalize();
    if (normal.dot(up) < 0) normal = -normal;
    if (normal.dot(up) < cos_max_tilt) continue;         // prior: roughly horizontal
    if (std::fabs(normal.x()) > sin_max_roll) continue;  // ... and the camera not rolled much
    GroundPlane plane;
    Eigen::Vector4f abcd;
    abcd << normal, -normal.dot(a);
    if (!GroundPlane::FromCoefficients(abcd, &plane)) continue;
    if (plane.Normal().dot(up) < 0) continue;  // floor below the camera, not a ceiling above it
    std::size_t count = 0, under = 0;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& p : cloud) {
      const Eigen::Vector3f q = p.getVector3fMap();
      const float h = plane.HeightOf(q);
      if (std::fabs(h) <= config.inlier_band_m) {
        ++count;
        sum += q;
      } else if (h < -2.0f * config.inlier_band_m) {
        ++under;
      }
    }
    if (int(count) < config.min_inliers) continue;
    const Eigen::Vector3f centroid = sum / float(count);
    // "Lowest": a floor under a table top wins although it has fewer inliers. Symmetric, so a
    // plane crossing the floor (tilted through a floor–wall corner) does not pass for a floor
    // below the real one: the hypothesis' support must lie under the best plane while the best
    // plane's support does not lie under the hypothesis; otherwise more inliers win.
    const bool floor_like = under * 10 <= count;
    bool better = !best.found;
    if (best.found && floor_like != best_floor_like) {
      better = floor_like;
    } else if (best.found) {
      const bool this_under_best = best.plane.HeightOf(centroid) < -config.inlier_band_m;
      const bool best_under_this = plane.HeightOf(best_centroid) < -config.inlier_band_m;
      better = this_under_best != best_under_this ? this_under_best : count > best.inliers;
    }
    if (better) best_floor_like = floor_like;
    if (better) {
      best.found = true;
      best.plane = plane;
      best.inliers = count;
      best_centroid = centroid;
    }
  }
  if (!best.found) return best;
  // Two least-squares refits: the band around the hypothesis, then around the fit.
  for (int pass = 0; pass < 2; ++pass) {
    const auto idx = InlierIndices(cloud, best.plane, config.inlier_band_m);
    GroundPlane refit;
    if (int(idx.size()) < config.min_inliers || !FitPlane(cloud, idx, best.plane, &refit)) break;
    best.plane = refit;
  }
  best.inliers = InlierIndices(cloud, best.plane, config.inlier_band_m).size();
  std::size_t under = 0;
  for (const auto& p : cloud)
    under += best.plane.HeightOf(p.getVector3fMap()) < -2.0f * config.inlier_band_m;
  best.floor_like = under * 10 <= best.inliers;
  // A hypothesis crossing a wall gathers a strip of it; its refit turns into the wall. The prior
  // must hold for the final plane too.
  if (best.plane.Normal().dot(up) < cos_max_tilt ||
      std::fabs(best.plane.Normal().x()) > sin_max_roll || int(best.inliers) < config.min_inliers)
    best.found = false;
  return best;
}

GroundEstimate RefitGround(const Cloud& cloud, const GroundPlane& previous,
                           const GroundConfig& config, const GroundPlane* anchor) {
  GroundEstimate out;
  out.plane = previous;
  const auto idx = InlierIndices(cloud, previous, config.inlier_band_m);
  out.inliers = idx.size();
  if (int(idx.size()) < config.min_inliers) return out;
  GroundPlane refit;
  if (!FitPlane(cloud, idx, previous, &refit)) return out;
  if (anchor && (PlaneAngleDeg(refit, *anchor) > config.max_refit_deg ||
                 std::fabs(refit.coeffs[3] - anchor->coeffs[3]) > config.max_refit_shift_m))
    return out;
  out.found = true;
  out.plane = refit;
  return out;
}

std::vector<int> AboveGroundIndices(const Cloud& cloud, const GroundPlane& plane, float band_m) {
  std::vector<int> idx;
  idx.reserve(cloud.size());
  for (int i = 0; i < int(cloud.size()); ++i) {
    if (std::fabs(plane.HeightOf(cloud[i].getVector3fMap())) > band_m) idx.push_back(i);
  }
  return idx;
}

float PlaneAngleDeg(const GroundPlane& a, const GroundPlane& b) {
  const float c = std::clamp(std::fabs(a.Normal().dot(b.Normal())), 0.0f, 1.0f);
  return std::acos(c) * 180.0f / kPi;
}

}  // namespace pptrack
