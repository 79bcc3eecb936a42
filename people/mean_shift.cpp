#include "people/mean_shift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "filters/validate.hpp"

namespace pptrack {

bool MeanShiftConfig::IsValid(std::string* error) const {
  if (grey_bits < 1 || grey_bits > 8) return Violation(error, "1 <= mean-shift grey_bits <= 8");
  if (!(edge_threshold >= 0)) return Violation(error, "mean-shift edge_threshold >= 0");
  if (!(min_shift_px > 0)) return Violation(error, "mean-shift min_shift_px > 0");
  if (max_iterations < 1 || max_iterations > 1000)
    return Violation(error, "1 <= mean-shift max_iterations <= 1000");
  if (parts < 1 || parts > 16) return Violation(error, "1 <= mean-shift parts <= 16");
  if (!(parts_weight >= 0 && parts_weight <= 1))
    return Violation(error, "0 <= mean-shift parts_weight <= 1");
  for (float s : side_starts)
    if (!(s > 0 && s <= 10)) return Violation(error, "0 < mean-shift side start <= 10 widths");
  if (max_samples < 0) return Violation(error, "mean-shift max_samples >= 0");
  if (scales.empty()) return Violation(error, "mean-shift scales not empty");
  for (float s : scales)
    if (!(s > 0.1f && s < 10.0f)) return Violation(error, "0.1 < mean-shift scale < 10");
  if (!(scale_gamma > 0 && scale_gamma <= 1)) return Violation(error, "0 < scale_gamma <= 1");
  if (!(lost_distance > 0 && lost_distance <= 1))
    return Violation(error, "0 < mean-shift lost_distance <= 1");
  return true;
}

MeanShiftConfig MeanShiftConfig::Thesis() { return MeanShiftConfig{}.WithThesisModel(); }

MeanShiftConfig MeanShiftConfig::WithThesisModel() const {
  MeanShiftConfig c = *this;
  c.parts = 1;
  c.side_starts.clear();
  c.max_samples = 0;
  return c;
}

namespace {

// The bins of `grey` (a frame or a region of one) into `out` (the same size), with `dx`, `dy`
// buffers for the Sobel derivatives. On a region, cv::Sobel reads the pixels around it from the
// frame (no BORDER_ISOLATED), so each bin is the one FeatureImage gives on the whole frame.
void ComputeFeatures(const cv::Mat& grey, const MeanShiftConfig& config, cv::Mat out, cv::Mat dx,
                     cv::Mat dy) {
  const int shift = 8 - config.grey_bits;
  if (config.edge_feature) {
    cv::Sobel(grey, dx, CV_16S, 1, 0, 3);  // ∂I/∂x, ∂I/∂y by Sobel operators (§3.3)
    cv::Sobel(grey, dy, CV_16S, 0, 1, 3);
  }
  // Eqs. (25), (27): G(x) = |∇I| > Th sets the edge bit, compared squared. The squares are whole
  // numbers (|∂I| ≤ 4 · 255), so "> Th²" is "> floor(Th²)" in integers, which the compiler
  // vectorises (the float form cost 1.1 ms of a 640 × 480 frame, against 0.1 ms per Sobel).
  // (Th² as a float, as the float form compared with: m < 2^24 is exact in a float, so m > Th² ⟺
  // m > floor(Th²) holds bit for bit.)
  const float th2 = config.edge_threshold * config.edge_threshold;
  const std::int32_t th = th2 >= 2.1e9f ? INT32_MAX : std::int32_t(std::floor(th2));
  const std::uint16_t edge_bin = std::uint16_t(1u << config.grey_bits);
  for (int v = 0; v < grey.rows; ++v) {
    const std::uint8_t* g = grey.ptr<std::uint8_t>(v);
    std::uint16_t* f = out.ptr<std::uint16_t>(v);
    if (!config.edge_feature) {
      for (int u = 0; u < grey.cols; ++u) f[u] = std::uint16_t(g[u] >> shift);
      continue;
    }
    const std::int16_t* gx = dx.ptr<std::int16_t>(v);
    const std::int16_t* gy = dy.ptr<std::int16_t>(v);
    for (int u = 0; u < grey.cols; ++u) {
      const std::int32_t m = std::int32_t(gx[u]) * gx[u] + std::int32_t(gy[u]) * gy[u];
      f[u] = std::uint16_t((g[u] >> shift) | (m > th ? edge_bin : 0));
    }
  }
}

}  // namespace

cv::Mat FeatureImage(const cv::Mat& grey, const MeanShiftConfig& config) {
  CV_Assert(grey.type() == CV_8UC1);
  cv::Mat features(grey.size(), CV_16UC1);
  ComputeFeatures(grey, config, features, cv::Mat(), cv::Mat());
  return features;
}

LazyFeatureImage::LazyFeatureImage(const LazyFeatureImage& o) : config_(o.config_) {}

LazyFeatureImage& LazyFeatureImage::operator=(const LazyFeatureImage& o) {
  if (this != &o) *this = LazyFeatureImage(o);
  return *this;
}

void LazyFeatureImage::Reset(const cv::Mat& grey, const MeanShiftConfig& config) {
  CV_Assert(grey.type() == CV_8UC1);
  grey_ = grey;
  config_ = config;
  features_.create(grey.size(), CV_16UC1);  // kept while the frame size stays
  dx_.create(kTileHeight, kTileWidth, CV_16SC1);
  dy_.create(kTileHeight, kTileWidth, CV_16SC1);
  tiles_x_ = (grey.cols + kTileWidth - 1) / kTileWidth;
  tiles_y_ = (grey.rows + kTileHeight - 1) / kTileHeight;
  done_.assign(std::size_t(tiles_x_) * std::size_t(tiles_y_), 0);
  computed_ = 0;
}

const cv::Mat& LazyFeatureImage::Ensure(const cv::Rect& region) {
  const cv::Rect r = region & cv::Rect(0, 0, grey_.cols, grey_.rows);
  if (r.empty()) return features_;
  for (int ty = r.y / kTileHeight; ty <= (r.y + r.height - 1) / kTileHeight; ++ty)
    for (int tx = r.x / kTileWidth; tx <= (r.x + r.width - 1) / kTileWidth; ++tx) {
      std::uint8_t& done = done_[std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx)];
      if (done) continue;
      const cv::Rect t = cv::Rect(tx * kTileWidth, ty * kTileHeight, kTileWidth, kTileHeight) &
                         cv::Rect(0, 0, grey_.cols, grey_.rows);
      const cv::Rect in_buffer(0, 0, t.width, t.height);
      ComputeFeatures(grey_(t), config_, features_(t), dx_(in_buffer), dy_(in_buffer));
      done = 1;
      ++computed_;
    }
  return features_;
}

namespace {

// Calls fn(u, v, bin, k) for each pixel of the ellipse inscribed in `box`, k = 1 − r² the
// Epanechnikov profile at its normalised distance r from the centre.
template <class Fn>
void ForEachInEllipse(const cv::Mat& features, const ImageBox& box, Fn fn, int step = 1) {
  const float a = box.width / 2, b = box.height / 2, cx = box.cx(), cy = box.cy();
  if (!(a > 0 && b > 0)) return;
  // Every step-th row and column of the image (a grid fixed to the image, not to the box).
  auto up = [step](int x) { return (x + step - 1) / step * step; };
  const int v0 = up(std::max(0, int(std::ceil(cy - b)))),
            v1 = std::min(features.rows - 1, int(cy + b));
  const float inv_a2 = 1 / (a * a), inv_b2 = 1 / (b * b);
  for (int v = v0; v <= v1; v += step) {
    const float dv2 = (v - cy) * (v - cy) * inv_b2;
    if (dv2 >= 1) continue;
    const float half = a * std::sqrt(1 - dv2);  // the ellipse's half-width on this row
    const int u0 = up(std::max(0, int(std::ceil(cx - half))));
    const int u1 = std::min(features.cols - 1, int(std::floor(cx + half)));
    const std::uint16_t* f = features.ptr<std::uint16_t>(v);
    for (int u = u0; u <= u1; u += step) {
      const float r2 = (u - cx) * (u - cx) * inv_a2 + dv2;
      if (r2 < 1) fn(u, v, f[u], 1 - r2);
    }
  }
}

// The pixels ForEachInEllipse may visit (a superset; Ensure clips it to the frame).
cv::Rect EllipseBounds(const ImageBox& box) {
  const float a = box.width / 2, b = box.height / 2, cx = box.cx(), cy = box.cy();
  if (!(a > 0 && b > 0) || !std::isfinite(cx) || !std::isfinite(cy)) return {};
  const double u0 = std::floor(cx - a), v0 = std::floor(cy - b);
  const double u1 = std::ceil(cx + a), v1 = std::ceil(cy + b);
  if (u1 < 0 || v1 < 0 || u0 > 1e6 || v0 > 1e6) return {};
  const int x = int(std::max(0.0, u0)), y = int(std::max(0.0, v0));
  return {x, y, int(std::min(1e6, u1)) - x + 1, int(std::min(1e6, v1)) - y + 1};
}

ImageBox Centred(const ImageBox& b, float cx, float cy) {
  return {cx - b.width / 2, cy - b.height / 2, b.width, b.height};
}

// The band of row v in the ellipse of `box` cut into `parts` horizontal bands.
struct Bands {
  Bands(const ImageBox& box, int parts)
      : top(box.y), scale(parts / std::max(1e-6f, box.height)), last(parts - 1) {}
  int operator()(int v) const { return std::clamp(int((v - top) * scale), 0, last); }
  float top, scale;
  int last;
};

// The whole ellipse's kernel-weighted histogram (Eqs. 9–10), then one per band: `bins` entries
// each, each normalised to sum 1; each band's share of the kernel's mass in `mass`. Every
// step-th row and column.
void BandHistograms(const cv::Mat& features, const ImageBox& box, int bins, int parts, int step,
                    std::vector<float>* hist, std::vector<double>* mass) {
  hist->assign(std::size_t(bins * (parts + 1)), 0.0f);
  mass->assign(std::size_t(parts), 0.0);
  float* h = hist->data();
  double* m = mass->data();
  const Bands band(box, parts);
  ForEachInEllipse(
      features, box,
      [&](int, int v, std::uint16_t bin, float k) {
        const int j = band(v);
        h[(j + 1) * bins + bin] += k;  // Eq. (9) in band j
        m[j] += k;
      },
      step);
  double all = 0;
  for (int j = 0; j < parts; ++j) all += m[j];
  for (int j = 0; j < parts; ++j) {
    float* hj = h + (j + 1) * bins;
    for (int u = 0; u < bins; ++u) {
      h[u] += hj[u];                              // the whole ellipse's
      if (m[j] > 0) hj[u] = float(hj[u] / m[j]);  // Eq. (10) in band j
    }
    m[j] = all > 0 ? m[j] / all : 0.0;
  }
  if (all > 0)
    for (int u = 0; u < bins; ++u) h[u] = float(h[u] / all);  // Eq. (10)
}

// Eq. (29) of `bins` entries of two histograms, without the clamp to 1.
double BhattacharyyaAt(const float* p, const float* q, int bins) {
  double rho = 0;
  for (int u = 0; u < bins; ++u) rho += std::sqrt(double(p[u]) * q[u]);
  return rho;
}

}  // namespace

std::vector<float> EllipseHistogram(const cv::Mat& features, const ImageBox& box, int bins) {
  std::vector<float> hist(std::size_t(bins), 0.0f);
  double total = 0;
  ForEachInEllipse(features, box, [&](int, int, std::uint16_t bin, float k) {
    hist[bin] += k;  // Eq. (9): k(‖(x_i − x) / h‖²) δ[b(x_i) − u]
    total += k;
  });
  if (total > 0)
    for (float& h : hist) h = float(h / total);  // Eq. (10): C normalises to sum 1
  return hist;
}

double BoxError(const ImageBox& t, const ImageBox& e) {
  return std::sqrt(std::pow(t.cx() - e.cx(), 2) + std::pow(t.cy() - e.cy(), 2) +
                   std::pow(t.height - e.height, 2) + std::pow(t.width - e.width, 2));
}

double Bhattacharyya(const std::vector<float>& p, const std::vector<float>& q) {
  double rho = 0;
  for (std::size_t u = 0; u < p.size() && u < q.size(); ++u) rho += std::sqrt(double(p[u]) * q[u]);
  return std::min(1.0, rho);  // Eq. (29)
}

bool MeanShiftTracker::Init(const cv::Mat& grey, const ImageBox& box, std::string* error) {
  if (!config_.IsValid(error)) return false;
  if (grey.empty() || grey.type() != CV_8UC1) {
    *error = "the first image is empty or not 8-bit grey";
    return false;
  }
  if (!std::isfinite(box.x) || !std::isfinite(box.y) || !(box.width >= 2) || !(box.height >= 2) ||
      !std::isfinite(box.width) || !std::isfinite(box.height)) {
    *error = "the initial box needs finite x, y and w, h >= 2 px";
    return false;
  }
  const float ix =
      std::max(0.0f, std::min(box.x + box.width, float(grey.cols)) - std::max(box.x, 0.0f));
  const float iy =
      std::max(0.0f, std::min(box.y + box.height, float(grey.rows)) - std::max(box.y, 0.0f));
  if (ix * iy < 0.5f * box.width * box.height) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "the initial box %g,%g,%g,%g is not (at least half) inside the %dx%d image",
                  box.x, box.y, box.width, box.height, grey.cols, grey.rows);
    *error = text;
    return false;
  }
  size_ = grey.size();
  box_ = box;
  vx_ = vy_ = 0;
  std::vector<double> mass;  // q̂, Eqs. (8)–(10), from every pixel of the first box
  BandHistograms(FeatureImage(grey, config_), box, bins(), config_.parts, 1, &model_, &mass);
  return true;
}

int MeanShiftTracker::SampleStep(const ImageBox& box) const {
  if (config_.max_samples <= 0) return 1;
  const double pixels = 0.25 * M_PI * double(box.width) * double(box.height);  // the ellipse's
  return std::max(1, int(std::ceil(std::sqrt(pixels / config_.max_samples))));
}

double MeanShiftTracker::Rho(const cv::Mat& features, const ImageBox& box, int step,
                             std::vector<float>* p) const {
  const int n = bins(), parts = config_.parts;
  std::vector<double> mass;
  BandHistograms(features, box, n, parts, step, p, &mass);
  const double whole = BhattacharyyaAt(p->data(), model_.data(), n);
  if (parts == 1) return std::min(1.0, whole);  // Eq. (29)
  // ρ = (1 − λ) ρ_whole + λ Σ_j m_j ρ_j: each band's Eq. (29) weighted by its share of the
  // candidate's kernel mass.
  double banded = 0;
  for (int j = 0; j < parts; ++j)
    banded += mass[std::size_t(j)] *
              BhattacharyyaAt(p->data() + (j + 1) * n, model_.data() + (j + 1) * n, n);
  const double lambda = config_.parts_weight;
  return std::min(1.0, (1 - lambda) * whole + lambda * banded);
}

double MeanShiftTracker::Likeness(const cv::Mat& grey, const ImageBox& box) const {
  if (model_.empty() || grey.empty() || grey.type() != CV_8UC1) return 0;
  std::vector<float> p;
  return Rho(FeatureImage(grey, config_), box, SampleStep(box), &p);
}

MeanShiftResult MeanShiftTracker::Search(LazyFeatureImage* lazy, ImageBox box) const {
  const int n = bins(), parts = config_.parts, step = SampleStep(box);
  const float lambda = parts > 1 ? config_.parts_weight : 0.0f;
  // The bins of the pixels the ellipse of `b` covers (computed on first use).
  auto features = [lazy](const ImageBox& b) -> const cv::Mat& {
    return lazy->Ensure(EllipseBounds(b));
  };
  std::vector<float> p, pn;
  double rho = Rho(features(box), box, step, &p);
  MeanShiftResult r;
  std::vector<float> w(p.size());
  for (r.iterations = 0; r.iterations < config_.max_iterations; ++r.iterations) {
    // Eq. (17): w_i = sqrt(q_u / p_u(y0)) for the bin u of pixel i; with the Epanechnikov
    // profile the new centre is the w-weighted mean of the pixels in the ellipse. With bands,
    // ρ's linear term is (1 − λ) of the whole ellipse's plus λ of pixel i's band's (m_j C_j is
    // the same for every band), so w_i = (1 − λ) w_whole + λ w_band.
    for (std::size_t u = 0; u < w.size(); ++u) w[u] = p[u] > 0 ? std::sqrt(model_[u] / p[u]) : 0.0f;
    double sw = 0, sx = 0, sy = 0;
    const Bands band(box, parts);
    ForEachInEllipse(
        features(box), box,
        [&](int u, int v, std::uint16_t bin, float) {
          const float wi =
              lambda > 0 ? (1 - lambda) * w[bin] + lambda * w[(band(v) + 1) * n + bin] : w[bin];
          sw += wi;
          sx += wi * u;
          sy += wi * v;
        },
        step);
    if (!(sw > 0)) break;
    ImageBox next = Centred(box, float(sx / sw), float(sy / sw));
    double rn = Rho(features(next), next, step, &pn);
    // Comaniciu et al.'s step 5: while ρ fell, move half-way back.
    for (int k = 0; k < 5 && rn < rho; ++k) {
      const float dx = next.cx() - box.cx(), dy = next.cy() - box.cy();
      if (std::hypot(dx, dy) < config_.min_shift_px) break;
      next = Centred(box, box.cx() + dx / 2, box.cy() + dy / 2);
      rn = Rho(features(next), next, step, &pn);
    }
    const float moved = std::hypot(next.cx() - box.cx(), next.cy() - box.cy());
    box = next, rho = rn;
    std::swap(p, pn);
    if (moved < config_.min_shift_px) {
      ++r.iterations;
      break;
    }
  }
  r.box = box;
  r.rho = rho;
  return r;
}

MeanShiftResult MeanShiftTracker::Track(const cv::Mat& grey) {
  MeanShiftResult best;
  if (model_.empty() || grey.size() != size_ || grey.type() != CV_8UC1) {
    best.box = box_;
    best.lost = true;
    return best;
  }
  // Only the tiles the search's ellipses reach: on a 640 × 480 frame with one person, a few
  // percent of the frame.
  features_.Reset(grey, config_);
  best.rho = -1;
  const float px = box_.cx() + (config_.predict_motion ? vx_ : 0);
  const float py = box_.cy() + (config_.predict_motion ? vy_ : 0);
  for (float s : config_.scales) {  // ±10 % sizes around the last one; the best ρ kept
    const ImageBox start{px - box_.width * s / 2, py - box_.height * s / 2, box_.width * s,
                         box_.height * s};
    const MeanShiftResult r = Search(&features_, start);
    if (r.rho > best.rho) best = r;
  }
  // The side starts, at the last size: scored where they start, the search run from the best.
  std::vector<float> p;
  double top = -1;
  ImageBox from;
  for (float side : config_.side_starts)
    for (float dir : {-1.0f, 1.0f}) {
      const ImageBox b = Centred(box_, px + dir * side * box_.width, py);
      const double rho = Rho(features_.Ensure(EllipseBounds(b)), b, SampleStep(b), &p);
      if (rho > top) top = rho, from = b;
    }
  if (top >= 0) {
    const MeanShiftResult r = Search(&features_, from);
    if (r.rho > best.rho) best = r;
  }
  const float g = config_.scale_gamma;
  const float w = g * best.box.width + (1 - g) * box_.width,
              h = g * best.box.height + (1 - g) * box_.height;
  vx_ = best.box.cx() - box_.cx(), vy_ = best.box.cy() - box_.cy();
  box_ = {best.box.cx() - w / 2, best.box.cy() - h / 2, w, h};
  best.box = box_;
  best.rho = Rho(features_.Ensure(EllipseBounds(box_)), box_, SampleStep(box_), &p);
  best.distance = std::sqrt(std::max(0.0, 1 - best.rho));  // Eq. (30)
  best.lost = best.distance > config_.lost_distance;
  return best;
}

bool OpenCvHistogramTracker::Init(const cv::Mat& grey, const ImageBox& box, std::string* error) {
  if (!config_.IsValid(error)) return false;
  const cv::Rect r = cv::Rect(int(std::round(box.x)), int(std::round(box.y)),
                              int(std::round(box.width)), int(std::round(box.height))) &
                     cv::Rect(0, 0, grey.cols, grey.rows);
  if (grey.empty() || grey.type() != CV_8UC1 || r.width < 2 || r.height < 2) {
    *error = "OpenCV tracker: an 8-bit grey image and a box inside it are needed";
    return false;
  }
  const cv::Mat f = FeatureImage(grey, config_);
  const int bins = (config_.edge_feature ? 2 : 1) << config_.grey_bits;
  const float range[] = {0, float(bins)};
  const float* ranges[] = {range};
  const int channels[] = {0};
  cv::Mat roi = f(r);
  cv::calcHist(&roi, 1, channels, cv::Mat(), hist_, 1, &bins, ranges);
  cv::normalize(hist_, hist_, 0, 255, cv::NORM_MINMAX);
  window_ = r;
  return true;
}

ImageBox OpenCvHistogramTracker::Track(const cv::Mat& grey) {
  const cv::Mat f = FeatureImage(grey, config_);
  const int bins = (config_.edge_feature ? 2 : 1) << config_.grey_bits;
  const float range[] = {0, float(bins)};
  const float* ranges[] = {range};
  const int channels[] = {0};
  cv::Mat back;
  cv::calcBackProject(&f, 1, channels, hist_, back, ranges);
  // OpenCV's camshift sample masks the back projection to plausible pixels (saturation and value
  // ranges); the thermal counterpart: warm pixels, above the frame's mean + 1 s.d. Without it
  // the ground's bins at the box's rim let CamShift's window grow over the whole frame.
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  cv::Mat warm;
  cv::threshold(grey, warm, mean[0] + sd[0], 255, cv::THRESH_BINARY);
  back.convertTo(back, CV_8U);  // the input's depth (16-bit bins) out; the hist is 0–255
  back &= warm;
  const cv::TermCriteria stop(cv::TermCriteria::EPS | cv::TermCriteria::COUNT,
                              config_.max_iterations, config_.min_shift_px);
  if (method_ == Method::kMeanShift) {
    cv::meanShift(back, window_, stop);
  } else {
    const cv::RotatedRect rr = cv::CamShift(back, window_, stop);
    // CamShift's own window is the next search's start; the reported box is the upright box of
    // the ellipse it fitted.
    const cv::Rect b = rr.boundingRect() & cv::Rect(0, 0, grey.cols, grey.rows);
    if (b.area() > 0) return {float(b.x), float(b.y), float(b.width), float(b.height)};
  }
  return {float(window_.x), float(window_.y), float(window_.width), float(window_.height)};
}

}  // namespace pptrack
