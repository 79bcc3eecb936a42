#include "people/particle_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "filters/validate.hpp"

namespace pptrack {

bool ParticleFilterConfig::IsValid(std::string* error) const {
  // 10^5 particles take ~2.5 MB per track (10^9 did not fit in memory).
  if (particles < 2 || particles > 100000)
    return Violation(error, "2 <= tracker particles <= 100000");
  if (!(sigma_accel > 0.0f)) return Violation(error, "tracker sigma_accel > 0");
  if (!(init_speed_sigma >= 0.0f)) return Violation(error, "tracker init_speed_sigma >= 0");
  return true;
}

Eigen::Matrix4f ProcessNoise(double dt, float sigma_ax, float sigma_ay) {
  Eigen::Matrix<float, 4, 2> G;  // Eq. (4)
  const float t = float(dt), h = 0.5f * t * t;
  G << h, 0, 0, h, t, 0, 0, t;
  const Eigen::Vector2f var(sigma_ax * sigma_ax, sigma_ay * sigma_ay);
  return G * var.asDiagonal() * G.transpose();  // Eq. (6)
}

Eigen::Matrix2f ObservationNoise(float voxel_m, float range_m, float body_m, float depth_coeff) {
  const float sigma_v = voxel_m / std::sqrt(12.0f);
  const float sigma_d = depth_coeff * range_m * range_m;
  return Eigen::Matrix2f::Identity() *
         (sigma_v * sigma_v + sigma_d * sigma_d + body_m * body_m);  // Eq. (7) + body
}

float MahalanobisSquared(const Eigen::Vector2f& z, const Eigen::Vector2f& predicted,
                         const Eigen::Matrix2f& S) {
  const Eigen::Vector2f r = z - predicted;  // Eq. (13)
  return r.dot(S.ldlt().solve(r));          // Eq. (12)
}

ParticleFilter::ParticleFilter(const ParticleFilterConfig& config, std::uint32_t seed)
    : config_(config), rng_(seed) {}

void ParticleFilter::Init(const Eigen::Vector2f& z, const Eigen::Matrix2f& R) {
  const int n = config_.particles;
  x_.resize(n);
  w_.assign(n, 1.0 / n);
  const Eigen::Matrix2f L = R.llt().matrixL();
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (auto& p : x_) {
    const Eigen::Vector2f pos = z + L * Eigen::Vector2f(g(rng_), g(rng_));
    p << pos, config_.init_speed_sigma * g(rng_), config_.init_speed_sigma * g(rng_);
  }
}

void ParticleFilter::Predict(double dt) {
  std::normal_distribution<float> g(0.0f, config_.sigma_accel);
  const float t = float(dt), h = 0.5f * t * t;
  for (auto& p : x_) {
    const float ax = g(rng_), ay = g(rng_);
    // Eq. (3): F x + G a with F, G of Eq. (4).
    p[0] += t * p[2] + h * ax;
    p[1] += t * p[3] + h * ay;
    p[2] += t * ax;
    p[3] += t * ay;
  }
}

void ParticleFilter::Update(const Eigen::Vector2f& z, const Eigen::Matrix2f& R) {
  const Eigen::Matrix2f R_inv = R.inverse();
  std::vector<double> log_w(x_.size());
  double max_log = -1e300;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const Eigen::Vector2f r = z - x_[i].head<2>();
    log_w[i] = std::log(w_[i]) - 0.5 * double(r.dot(R_inv * r));  // Eq. (9), q = prior
    max_log = std::max(max_log, log_w[i]);
  }
  double sum = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) sum += (w_[i] = std::exp(log_w[i] - max_log));
  for (double& w : w_) w /= sum;  // Eq. (10)
  if (EffectiveSampleSize() < 0.5 * double(x_.size())) ResampleSystematic();
}

double ParticleFilter::EffectiveSampleSize() const {
  double s = 0;
  for (double w : w_) s += w * w;
  return s > 0 ? 1.0 / s : 0.0;
}

void ParticleFilter::ResampleSystematic() {
  const std::size_t n = x_.size();
  std::vector<Eigen::Vector4f> out(n);
  const double step = 1.0 / double(n);
  double u = std::uniform_real_distribution<double>(0.0, step)(rng_), cumulative = w_[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (u > cumulative && i + 1 < n) cumulative += w_[++i];
    out[k] = x_[i];
    u += step;
  }
  x_.swap(out);
  w_.assign(n, step);
  ++resamples_;
}

Eigen::Vector4f ParticleFilter::Mean() const {
  Eigen::Vector4d m = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < x_.size(); ++i) m += w_[i] * x_[i].cast<double>();  // Eq. (11)
  return m.cast<float>();
}

Eigen::Matrix4f ParticleFilter::Covariance() const {
  const Eigen::Vector4d m = Mean().cast<double>();
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const Eigen::Vector4d d = x_[i].cast<double>() - m;
    c += w_[i] * d * d.transpose();
  }
  return c.cast<float>();
}

}  // namespace pptrack
