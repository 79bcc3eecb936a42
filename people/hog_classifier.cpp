#include "people/hog_classifier.hpp"

#include <algorithm>
#include <cmath>

#include "filters/validate.hpp"

namespace pptrack {

HogBounds DefaultHogBounds(HogClassifierKind kind) {
  if (kind == HogClassifierKind::kPcl) return {-1.5, 2.0};  // robot-person-tracking §3.3
  // OpenCV's Dalal–Triggs SVM (pptrack's HOG gives its scores), best window of the scale/offset search: the minimum lies between
  // the people and the background clusters of five_people.pcd, the maximum about at the best
  // person (docs/BENCHMARKS.md).
  return {-0.5, 2.5};
}

bool HogConfig::IsValid(std::string* error) const {
  if (kind == HogClassifierKind::kPcl && svm_path.empty())
    return Violation(error, "--svm FILE given for PCL");
  if (scales.empty()) return Violation(error, "hog scales not empty");
  for (float s : scales)
    if (!(s > 0.1f && s < 10.0f)) return Violation(error, "0.1 < every hog scale < 10");
  if (!(search_margin >= 0.0f && search_margin <= 2.0f))
    return Violation(error, "0 <= hog search_margin <= 2");
  if (stride_px < 1 || stride_px > 64) return Violation(error, "1 <= hog stride_px <= 64");
  if (kind == HogClassifierKind::kPptrack && stride_px % 8 != 0)
    return Violation(error,
                     "hog stride_px a multiple of 8 with the pptrack classifier (its blocks lie on "
                     "an 8 px grid; --classifier opencv takes any stride)");
  return true;
}

double HogSimilarity(double confidence, const HogBounds& b) {
  if (std::isnan(confidence)) return confidence;
  const double rho = (confidence - b.min_confidence) / (b.max_confidence - b.min_confidence);
  return std::clamp(rho, 0.0, 1.0);  // Eq. (18)
}

std::vector<double> HogClassifier::ScoreAll(const RgbImage& image,
                                            const std::vector<PersonCandidate>& people) const {
  std::vector<double> scores;
  scores.reserve(people.size());
  for (const auto& p : people) scores.push_back(Score(image, p));
  return scores;
}

std::unique_ptr<HogClassifier> HogClassifier::Create(const HogConfig& config, std::string* error) {
  if (!config.IsValid(error)) return nullptr;
  if (config.kind == HogClassifierKind::kPcl) return MakePclHogClassifier(config, error);
  if (config.kind == HogClassifierKind::kOpenCv) return MakeOpenCvHogClassifier(config);
  return MakePptrackHogClassifier(config);
}

}  // namespace pptrack
