#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace pptrack {

/// @brief Settings of one person's particle filter (robot-person-tracking.txt §3.1).
struct ParticleFilterConfig {
  int particles = 100;       ///< N; the paper uses 100
  float sigma_accel = 3.0f;  ///< σ_ax = σ_ay of the constant-velocity model's acceleration [m/s²]
  float init_speed_sigma = 0.5f;  ///< spread of the initial velocity [m/s]
  bool IsValid(std::string* error) const;
};

/// @brief State x = (x, y, ẋ, ẏ) (Eq. 1) of one person on the floor, as weighted particles.
class ParticleFilter {
 public:
  ParticleFilter(const ParticleFilterConfig& config, std::uint32_t seed);

  /// @brief Particles around observation z with covariance R; velocities ~ N(0, init_speed²).
  void Init(const Eigen::Vector2f& z, const Eigen::Matrix2f& R);
  /// @brief x_k = F x_{k−1} + G a_k, a_k ~ N(0, diag(σ_ax², σ_ay²)) (Eqs. 3–4).
  void Predict(double dt);
  /// @brief Weights ×= N(z; H x_i, R) (Eq. 9 with the prior as proposal), normalised (Eq. 10);
  /// systematic resampling when the effective sample size falls below N/2.
  void Update(const Eigen::Vector2f& z, const Eigen::Matrix2f& R);

  /// @brief Weighted mean of the particles (Eq. 11).
  Eigen::Vector4f Mean() const;
  /// @brief Weighted covariance of the particles.
  Eigen::Matrix4f Covariance() const;
  /// @brief Innovation covariance S = H P Hᵀ + R of a coming observation (used by Eq. 12).
  Eigen::Matrix2f InnovationCovariance(const Eigen::Matrix2f& R) const {
    return Covariance().topLeftCorner<2, 2>() + R;
  }
  double EffectiveSampleSize() const;
  int resamples() const { return resamples_; }

 private:
  void ResampleSystematic();

  ParticleFilterConfig config_;
  std::mt19937 rng_;
  std::vector<Eigen::Vector4f> x_;
  std::vector<double> w_;
  int resamples_ = 0;
};

/// @brief Process noise Q = G diag(σ_ax², σ_ay²) Gᵀ (Eq. 6).
Eigen::Matrix4f ProcessNoise(double dt, float sigma_ax, float sigma_ay);
/// @brief Observation noise R = (σ_v² + σ_d² + σ_b²) I: Eq. (7)'s σ_v, the voxel grid's
/// quantisation error (uniform over one voxel: voxel / √12), and σ_d, the depth error at range z
/// (coeff·z²), plus σ_b, how far a walking body's measured position moves with its limbs. Eq. (7)
/// alone (≈ 2 cm at 3 m) makes the likelihood so sharp that the particles stop covering the
/// observations and the estimate lags (measured in tracking_test); σ_b = 8 cm by default.
Eigen::Matrix2f ObservationNoise(float voxel_m, float range_m, float body_m = 0.08f,
                                 float depth_coeff = 1.4e-3f);
/// @brief D_M = z̃ᵀ S⁻¹ z̃ (Eq. 12) with z̃ = z − ẑ (Eq. 13).
float MahalanobisSquared(const Eigen::Vector2f& z, const Eigen::Vector2f& predicted,
                         const Eigen::Matrix2f& S);

}  // namespace pptrack
