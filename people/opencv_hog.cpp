// The one translation unit of people/ that includes OpenCV's objdetect: the search of a
// candidate's box for the best Dalal–Triggs window, scored by OpenCV's HOGDescriptor or by
// pptrack's own HOG (people/dalal_triggs_hog.hpp) with the same SVM.
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "people/area_resize.hpp"
#include "people/dalal_triggs_hog.hpp"
#include "people/hog_classifier.hpp"

namespace pptrack {
namespace {

// The windows of every scale around a candidate's projected box, each scaled to 64×128 px and
// scored by BestWindow; the candidate's score is the best of them.
class WindowSearchClassifier : public HogClassifier {
 public:
  explicit WindowSearchClassifier(const HogConfig& config) : config_(config) {}

  double Score(const RgbImage& image, const PersonCandidate& person) const override {
    return ScoreAll(image, {person}).front();
  }

  std::vector<double> ScoreAll(const RgbImage& image,
                               const std::vector<PersonCandidate>& people) const override {
    std::vector<double> scores(people.size(), std::numeric_limits<double>::quiet_NaN());
    if (image.empty() || people.empty()) return scores;
    Pyramid pyramid(
        cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data())));
    for (std::size_t i = 0; i < people.size(); ++i) scores[i] = ScoreOne(pyramid, people[i]);
    return scores;
  }

 private:
  // Gaussian pyramid of the frame, each level built when a window first needs it: every window
  // is cut from the level nearest its 64×128 size, so no resize reads more than twice the pixels
  // it writes.
  class Pyramid {
   public:
    explicit Pyramid(cv::Mat frame) : levels_{std::move(frame)} {
      for (cv::Size s = levels_[0].size(); s.height >= 256 && s.width >= 128;
           s = cv::Size((s.width + 1) / 2, (s.height + 1) / 2))
        ++count_;
    }
    int size() const { return count_; }
    const cv::Mat& operator[](int level) {
      while (int(levels_.size()) <= level) {
        // Each level's pixels in a buffer kept from frame to frame (per thread): fresh pages for
        // a 320×240 level on every frame cost a tenth of its pyrDown.
        thread_local std::vector<cv::Mat> kept;
        if (kept.size() < levels_.size()) kept.resize(levels_.size());
        cv::Mat& next = kept[levels_.size() - 1];
        cv::pyrDown(levels_.back(), next);
        levels_.push_back(next);
      }
      return levels_[level];
    }

   private:
    std::vector<cv::Mat> levels_;  // level 0: the frame; then views of the kept buffers
    int count_ = 1;
  };

  double ScoreOne(Pyramid& pyramid, const PersonCandidate& person) const {
    const float person_h = person.bottom_px.y() - person.top_px.y();
    if (!(person_h > 4.0f)) return std::numeric_limits<double>::quiet_NaN();
    // Nominal window: the person fills 75 % of its height (as PCL's classifier and Dalal–Triggs).
    const float win_h = person_h / 0.75f, win_w = win_h / 2.0f;
    const float cx = person.center_px.x(), cy = person.center_px.y();
    double best = -std::numeric_limits<double>::infinity();
    cv::Mat scaled;
    for (float s : config_.scales) {
      // Region = window of scale s grown by the margin, mapped so the window becomes 64×128.
      const double f = 128.0 / (win_h * s);
      int level = 0;
      while (level + 1 < pyramid.size() && f * (1 << (level + 1)) <= 1.0) ++level;
      const float k = 1.0f / float(1 << level);  // full resolution → this level
      const float rh = win_h * s * (1.0f + 2.0f * config_.search_margin) * k;
      const float rw = win_w * s * (1.0f + 2.0f * config_.search_margin) * k;
      const cv::Rect region(int(std::lround(cx * k - rw / 2)), int(std::lround(cy * k - rh / 2)),
                            std::max(1, int(std::lround(rw))), std::max(1, int(std::lround(rh))));
      const cv::Mat& img = pyramid[level];
      const double fl = f / k;  // what is left to scale at this level (in [0.5, 1] or > 1)
      // Area resampling down, bilinear up. Bilinear down, as OpenCV's detectMultiScale scales its
      // levels, would cut the resize from 405 to 60 µs per patch (140 × 200 → 89 × 179 px, as
      // long as OpenCV's HOG of it), but cost sim:occlusion seeds 1–10 MOTA 0.506 → 0.485 and
      // IDF1 0.657 → 0.632 (159 more misses), so it is not done. pptrack's classifier shrinks
      // with its own AreaResizer instead: the same pixels as INTER_AREA, in a fraction of the time.
      const cv::Size size(std::max(64, int(std::lround(region.width * fl))),
                          std::max(128, int(std::lround(region.height * fl))));
      if (!(fl < 1.0 && Shrink(img, region, size, &scaled))) {
        const cv::Mat patch = (region & cv::Rect(0, 0, img.cols, img.rows)) == region
                                  ? img(region)
                                  : CropReplicate(img, region);
        cv::resize(patch, scaled, size, 0, 0, fl < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
      }
      best = std::max(best, BestWindow(scaled));
    }
    return std::isfinite(best) ? best : std::numeric_limits<double>::quiet_NaN();
  }

  /// The region of `img`, with pixels outside the image repeated from its border.
  static cv::Mat CropReplicate(const cv::Mat& img, const cv::Rect& r) {
    const cv::Rect inside = r & cv::Rect(0, 0, img.cols, img.rows);
    if (inside.area() == 0) return cv::Mat(r.size(), img.type(), cv::Scalar::all(0));
    cv::Mat out;
    cv::copyMakeBorder(img(inside), out, inside.y - r.y, r.y + r.height - inside.y - inside.height,
                       inside.x - r.x, r.x + r.width - inside.x - inside.width,
                       cv::BORDER_REPLICATE);
    // Channel order does not matter: OpenCV's HOG takes, per pixel, the channel whose gradient
    // is largest.
    return out;
  }

 protected:
  /// The best SVM score of the 64×128 windows at the configured stride in `patch`; −∞ for none.
  virtual double BestWindow(const cv::Mat& patch) const = 0;
  /// `cv::resize(CropReplicate(img, region), *out, size, 0, 0, INTER_AREA)` done another way,
  /// pixel for pixel the same; false when this classifier leaves it to OpenCV.
  virtual bool Shrink(const cv::Mat& /*img*/, const cv::Rect& /*region*/, cv::Size /*size*/,
                      cv::Mat* /*out*/) const {
    return false;
  }

  HogConfig config_;
};

class OpenCvHogClassifier final : public WindowSearchClassifier {
 public:
  explicit OpenCvHogClassifier(const HogConfig& config) : WindowSearchClassifier(config) {
    hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  }
  HogClassifierKind kind() const override { return HogClassifierKind::kOpenCv; }

 private:
  double BestWindow(const cv::Mat& patch) const override {
    std::vector<cv::Point> hits;
    std::vector<double> weights;
    hog_.detect(patch, hits, weights, -1e9, cv::Size(config_.stride_px, config_.stride_px));
    double best = -std::numeric_limits<double>::infinity();
    for (double w : weights) best = std::max(best, w);
    return best;
  }

  cv::HOGDescriptor hog_;  // default: 64×128 window, 8 px cells, 16 px blocks, 9 bins
};

class PptrackHogClassifier final : public WindowSearchClassifier {
 public:
  explicit PptrackHogClassifier(const HogConfig& config)
      : WindowSearchClassifier(config), hog_(cv::HOGDescriptor::getDefaultPeopleDetector()) {}
  HogClassifierKind kind() const override { return HogClassifierKind::kPptrack; }

 private:
  double BestWindow(const cv::Mat& patch) const override {
    // One workspace per thread, kept: its buffers are the size of the largest patch, and
    // fresh pages for them on every call would cost more than the HOG.
    thread_local DalalTriggsHog::Workspace ws;
    thread_local std::vector<float> scores;
    int windows_x = 0;
    hog_.ScoreWindows(patch.data, patch.cols, patch.rows, patch.step, &ws, &scores, &windows_x);
    // Every window on the 8 px grid is scored; a coarser stride keeps every m-th of them.
    const int m = config_.stride_px / DalalTriggsHog::kStride;
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < scores.size(); ++i) {
      const int wx = int(i) % windows_x, wy = int(i) / windows_x;
      if (wx % m == 0 && wy % m == 0) best = std::max(best, double(scores[i]));
    }
    return best;
  }

  // pptrack's area resizing (people/area_resize.hpp): OpenCV's pixels, each source row summed
  // once instead of once for each destination row it weighs in, and a region past the image's
  // edge read at its clamped coordinates instead of copied with its border (a near person's
  // region at the coarsest level can be 5 times the image's height).
  bool Shrink(const cv::Mat& img, const cv::Rect& region, cv::Size size,
              cv::Mat* out) const override {
    if (img.type() != CV_8UC3 ||
        !AreaResizer::Handles(region.width, region.height, size.width, size.height))
      return false;
    thread_local AreaResizer resizer;
    out->create(size, CV_8UC3);
    return resizer.ResizeRegion(img.data, img.cols, img.rows, img.step, region.x, region.y,
                                region.width, region.height, out->data, size.width, size.height,
                                out->step);
  }

  DalalTriggsHog hog_;
};

}  // namespace

std::unique_ptr<HogClassifier> MakeOpenCvHogClassifier(const HogConfig& config) {
  return std::make_unique<OpenCvHogClassifier>(config);
}

std::unique_ptr<HogClassifier> MakePptrackHogClassifier(const HogConfig& config) {
  return std::make_unique<PptrackHogClassifier>(config);
}

}  // namespace pptrack
