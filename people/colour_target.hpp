#pragma once
/// @file The robot side of the hand-off (cooperative-surveillance.txt §3): finding the handed-over
/// person in the robot's own image by stochastic ellipses (§3.2, Eqs. 5–6), tracking them with a
/// colour particle filter (§3.3, Eqs. 7–9), and turn / forward / back decisions acted on only when
/// α frames agree.
#include <random>
#include <vector>

#include "people/camera.hpp"
#include "people/color_histogram.hpp"

namespace pptrack {

struct StochasticSearchConfig {
  int regions = 400;         ///< Nr random ellipses
  float aspect = 3.5f;       ///< height : width of every ellipse (a person)
  float min_height = 0.15f;  ///< ellipse heights, as fractions of the image's height
  float max_height = 0.9f;
  float sigmas = 2.0f;  ///< keep regions with B_i < μ − sigmas·σ
  /// The target counts as found only when the best region's B is below this (the μ − 2σ rule
  /// alone always keeps some region, also when the person is not in view).
  float max_distance = 0.5f;
  bool IsValid(std::string* error) const;
};

struct SearchResult {
  bool found = false;
  ImageBox box;              ///< mean centre and size of the kept regions
  int kept = 0;              ///< regions below μ − 2σ
  double best_distance = 1;  ///< the smallest B_i
  double mean = 0, sd = 0;   ///< μ_r, σ_r of the B_i
};

/// @brief §3.2: Nr ellipses with random centres and sizes (fixed 3.5 : 1), the Bhattacharyya
/// distance B_i (Eq. 5) of each one's histogram to `model`, those below μ − 2σ averaged. Not
/// found for an empty image or an invalid config.
SearchResult StochasticTargetSearch(const RgbImage& image, const ColorHistogram& model,
                                    const StochasticSearchConfig& config, std::mt19937* rng);

struct ColourFilterConfig {
  int particles = 100;
  float position_sigma = 0.08f;  ///< Gaussian step of the centre, × the target's height
  float weight_sigma = 0.1f;     ///< σ of Eq. (7)
  std::vector<float> scales{0.9f, 0.95f, 1.0f, 1.05f, 1.1f};  ///< sizes tried per frame
  bool IsValid(std::string* error) const;
};

/// @brief §3.3: particles over the ellipse's centre (its size is one state shared by all,
/// re-estimated each frame among `scales` of it), Gaussian propagation without a motion model
/// (the robot moves too), weights of Eq. (7), normalised (8), the estimate (9), systematic
/// resampling.
class ColourParticleFilter {
 public:
  explicit ColourParticleFilter(const ColourFilterConfig& config) : config_(config) {}
  void Init(const ImageBox& box, std::mt19937* rng);
  /// @brief The target's box in the next image; distance() its Bhattacharyya distance.
  ImageBox Step(const RgbImage& image, const ColorHistogram& model, std::mt19937* rng);
  double distance() const { return distance_; }
  const ImageBox& box() const { return box_; }

 private:
  ColourFilterConfig config_;
  std::vector<float> x_, y_;  // particle centres
  ImageBox box_;
  double distance_ = 1;
};

/// @brief What the robot does about the target (§3.3's last paragraphs).
enum class RobotMove { kStay, kTurnLeft, kTurnRight, kForward, kBack };
const char* RobotMoveName(RobotMove m);

struct MotionDeciderConfig {
  int alpha = 3;              ///< consecutive frames that must agree before the robot acts
  float centre_band = 0.15f;  ///< |target centre − image centre| above this × width: turn
  float scale_band = 0.1f;    ///< height outside (1 ± this) × the reference: forward / back
};

/// @brief Per frame: turn towards the side the target is on; else forward when it has shrunk
/// (gone away), back when it has grown; acted on only after α equal judgements in a row.
class MotionDecider {
 public:
  explicit MotionDecider(const MotionDeciderConfig& config) : config_(config) {}
  /// @brief `reference_height`: the target's height when the robot is at the right distance.
  RobotMove Update(const ImageBox& target, int image_width, float reference_height);

 private:
  MotionDeciderConfig config_;
  RobotMove last_ = RobotMove::kStay;
  int run_ = 0;
};

}  // namespace pptrack
