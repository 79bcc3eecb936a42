#pragma once
#include <memory>
#include <string>
#include <vector>

#include "people/camera.hpp"
#include "people/person.hpp"

namespace pptrack {

/// @brief Which HOG + linear SVM confirms candidates.
enum class HogClassifierKind {
  kPptrack,  ///< pptrack's own HOG (DalalTriggsHog) with OpenCV's Dalal–Triggs SVM: OpenCV's
             ///< scores, each block computed once
  kOpenCv,   ///< OpenCV's built-in Dalal–Triggs people detector (no file needed)
  kPcl,      ///< pcl::people::PersonClassifier with a linear SVM file
};

/// @brief Bounds of Eq. (18) on one classifier's confidence scale.
struct HogBounds {
  double min_confidence;  ///< maps to ρ_HOG = 0; also the default acceptance threshold
  double max_confidence;  ///< maps to ρ_HOG = 1
};

/// @brief The paper's bounds for PCL's SVM (−1.5, 2.0), and the ones measured for OpenCV's
/// (see README "HOG confirmation").
HogBounds DefaultHogBounds(HogClassifierKind kind);

/// @brief Settings of HOG confirmation.
struct HogConfig {
  HogClassifierKind kind = HogClassifierKind::kPptrack;  ///< classifier; default pptrack's HOG
  std::string svm_path;                                 ///< the PCL SVM file (kPcl only)
  /// Window scales tried around the projected box (pptrack, OpenCV); 1 = person fills 75 % of it.
  std::vector<float> scales{0.85f, 1.0f, 1.15f};
  float search_margin = 0.2f;  ///< the search region is the window grown by this on each side
  /// Window step inside the search region [px of the 64×128 window]; a multiple of 8 for kPptrack.
  int stride_px = 8;

  bool IsValid(std::string* error) const;
};

/// @brief Eq. (18) of robot-person-tracking.txt: ρ_HOG = (conf − min) / (max − min), clamped to
/// [0, 1]; NaN for a NaN confidence.
double HogSimilarity(double confidence, const HogBounds& bounds);

/// @brief A HOG + SVM person classifier scoring a candidate's image patch.
class HogClassifier {
 public:
  virtual ~HogClassifier() = default;
  /// @brief Raw SVM confidence of the candidate's patch (higher = more person-like); NaN when
  /// the projected box is empty.
  virtual double Score(const RgbImage& image, const PersonCandidate& person) const = 0;
  /// @brief Score of each candidate of one frame (a classifier may share work across them).
  virtual std::vector<double> ScoreAll(const RgbImage& image,
                                       const std::vector<PersonCandidate>& people) const;
  virtual HogClassifierKind kind() const = 0;

  /// @brief The classifier the config asks for; nullptr and *error set when it cannot be made
  /// (missing or malformed SVM file).
  static std::unique_ptr<HogClassifier> Create(const HogConfig& config, std::string* error);
};

/// @brief OpenCV's people detector, searching scales and offsets inside the enlarged box.
std::unique_ptr<HogClassifier> MakeOpenCvHogClassifier(const HogConfig& config);
/// @brief The same search and SVM as MakeOpenCvHogClassifier, scored by pptrack's DalalTriggsHog.
std::unique_ptr<HogClassifier> MakePptrackHogClassifier(const HogConfig& config);
/// @brief PCL's PersonClassifier with the SVM of `config.svm_path`; nullptr + *error on a bad file.
std::unique_ptr<HogClassifier> MakePclHogClassifier(const HogConfig& config, std::string* error);

}  // namespace pptrack
