#include "people/colour_target.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "filters/validate.hpp"

namespace pptrack {

bool StochasticSearchConfig::IsValid(std::string* error) const {
  if (regions < 3) return Violation(error, "stochastic search regions >= 3");
  if (!(aspect > 0)) return Violation(error, "stochastic search aspect > 0");
  if (!(min_height > 0 && min_height < max_height && max_height <= 2))
    return Violation(error, "0 < search min_height < max_height <= 2");
  if (!(sigmas >= 0)) return Violation(error, "search sigmas >= 0");
  if (!(max_distance > 0 && max_distance <= 1)) return Violation(error, "0 < max_distance <= 1");
  return true;
}

SearchResult StochasticTargetSearch(const RgbImage& image, const ColorHistogram& model,
                                    const StochasticSearchConfig& c, std::mt19937* rng) {
  SearchResult r;
  std::string invalid;
  if (image.empty() || !c.IsValid(&invalid)) return r;  // (fewer than 3 regions: no μ, σ)
  std::uniform_real_distribution<float> U(0, 1);
  std::vector<ImageBox> regions(std::size_t(c.regions));
  std::vector<double> b(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const float h = image.height * (c.min_height + (c.max_height - c.min_height) * U(*rng));
    const float w = h / c.aspect;
    const float cx = image.width * U(*rng), cy = image.height * U(*rng);
    regions[i] = {cx - w / 2, cy - h / 2, w, h};
    const ColorHistogram p = ComputeColorHistogram(image, regions[i]);
    b[i] = p.mass > 0 ? BhattacharyyaDistance(p, model) : 1.0;  // B_i, Eq. (5)
  }
  double mean = 0, var = 0;
  for (double x : b) mean += x / double(b.size());
  for (double x : b) var += (x - mean) * (x - mean) / double(b.size());
  r.mean = mean, r.sd = std::sqrt(var);
  r.best_distance = *std::min_element(b.begin(), b.end());
  const double cut = mean - c.sigmas * r.sd;
  double sx = 0, sy = 0, sw = 0, sh = 0;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (!(b[i] < cut)) continue;
    sx += regions[i].cx(), sy += regions[i].cy();
    sw += regions[i].width, sh += regions[i].height;
    ++r.kept;
  }
  if (r.kept == 0 || r.best_distance > c.max_distance) return r;
  const float w = float(sw / r.kept), h = float(sh / r.kept);
  r.box = {float(sx / r.kept) - w / 2, float(sy / r.kept) - h / 2, w, h};
  r.found = true;
  return r;
}

bool ColourFilterConfig::IsValid(std::string* error) const {
  if (particles < 1 || particles > 100000)
    return Violation(error, "1 <= colour filter particles <= 100000");
  if (!(position_sigma > 0)) return Violation(error, "colour filter position_sigma > 0");
  if (!(weight_sigma > 0)) return Violation(error, "colour filter weight_sigma > 0");
  if (scales.empty()) return Violation(error, "colour filter scales not empty");
  return true;
}

void ColourParticleFilter::Init(const ImageBox& box, std::mt19937*) {
  // "a sample set with all the samples equivalent to the target just found" (§3.3)
  x_.assign(std::size_t(config_.particles), box.cx());
  y_.assign(std::size_t(config_.particles), box.cy());
  box_ = box;
}

namespace {
// Eq. (7): π' = exp(−(1 − ρ) / 2σ²) / (√(2π) σ).
double Weight(double rho, double sigma) {
  return std::exp(-(1 - rho) / (2 * sigma * sigma)) / (std::sqrt(2 * M_PI) * sigma);
}
}  // namespace

ImageBox ColourParticleFilter::Step(const RgbImage& image, const ColorHistogram& model,
                                    std::mt19937* rng) {
  if (x_.empty()) return box_;
  const std::size_t n = x_.size();
  std::normal_distribution<float> step(0, config_.position_sigma * box_.height);
  std::vector<double> w(n);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x_[i] += step(*rng), y_[i] += step(*rng);  // propagation: Gaussian noise on the centre
    const ImageBox b{x_[i] - box_.width / 2, y_[i] - box_.height / 2, box_.width, box_.height};
    const ColorHistogram p = ComputeColorHistogram(image, b);
    w[i] = p.mass > 0 ? Weight(BhattacharyyaCoefficient(p, model), config_.weight_sigma) : 0.0;
    total += w[i];
  }
  if (!(total > 0)) {  // nothing like the model anywhere: stay, and say so
    distance_ = 1;
    return box_;
  }
  double ex = 0, ey = 0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] /= total;                           // Eq. (8)
    ex += w[i] * x_[i], ey += w[i] * y_[i];  // Eq. (9)
  }
  // The size: the scales around the last one, weighted by Eq. (7), averaged.
  double sw = 0, ss = 0;
  for (float s : config_.scales) {
    const float bw = box_.width * s, bh = box_.height * s;
    const ColorHistogram p =
        ComputeColorHistogram(image, {float(ex) - bw / 2, float(ey) - bh / 2, bw, bh});
    const double ws =
        p.mass > 0 ? Weight(BhattacharyyaCoefficient(p, model), config_.weight_sigma) : 0;
    sw += ws, ss += ws * s;
  }
  const float scale = sw > 0 ? float(ss / sw) : 1.0f;
  const float bw = box_.width * scale, bh = box_.height * scale;
  box_ = {float(ex) - bw / 2, float(ey) - bh / 2, bw, bh};
  distance_ = BhattacharyyaDistance(ComputeColorHistogram(image, box_), model);
  // Systematic resampling: one uniform offset, n evenly spaced pointers into the cumulative
  // weights; heavy particles are copied more often.
  std::vector<float> nx(n), ny(n);
  std::uniform_real_distribution<double> U(0, 1.0 / double(n));
  double cum = w[0], u = U(*rng);
  for (std::size_t i = 0, j = 0; i < n; ++i, u += 1.0 / double(n)) {
    while (u > cum && j + 1 < n) cum += w[++j];
    nx[i] = x_[j], ny[i] = y_[j];
  }
  x_.swap(nx), y_.swap(ny);
  return box_;
}

const char* RobotMoveName(RobotMove m) {
  switch (m) {
    case RobotMove::kStay:
      return "stay";
    case RobotMove::kTurnLeft:
      return "turn-left";
    case RobotMove::kTurnRight:
      return "turn-right";
    case RobotMove::kForward:
      return "forward";
    case RobotMove::kBack:
      return "back";
  }
  return "?";
}

RobotMove MotionDecider::Update(const ImageBox& t, int width, float reference_height) {
  RobotMove judged = RobotMove::kStay;
  const float off = t.cx() - 0.5f * float(width);
  if (off < -config_.centre_band * float(width))
    judged = RobotMove::kTurnLeft;
  else if (off > config_.centre_band * float(width))
    judged = RobotMove::kTurnRight;
  else if (t.height < (1 - config_.scale_band) * reference_height)
    judged = RobotMove::kForward;  // smaller: it went away
  else if (t.height > (1 + config_.scale_band) * reference_height)
    judged = RobotMove::kBack;
  run_ = judged == last_ ? run_ + 1 : 1;
  last_ = judged;
  return run_ >= config_.alpha ? judged : RobotMove::kStay;  // the action threshold α
}

}  // namespace pptrack
