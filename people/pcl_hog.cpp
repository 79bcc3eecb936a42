// The one translation unit of people/ that includes pcl/people (PCL's HOG person classifier).
#include <pcl/people/person_classifier.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "people/hog_classifier.hpp"

namespace pptrack {
namespace {

struct SvmFile {
  int window_height = 0, window_width = 0;
  float offset = 0;
  std::vector<float> weights;
};

/// PCL's SVM file format: "window_height: N", "window_width: N", "b: F", "weights: [F, F, ...]".
/// Parsed here (not with PersonClassifier::loadSVMFromFile) so a bad file gets a precise error.
bool ParseSvmFile(const std::string& path, SvmFile* svm, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open SVM file";
    return false;
  }
  auto value_of = [&](const char* key, std::string* value) {
    std::string line;
    if (!std::getline(in, line) || line.rfind(key, 0) != 0) {
      *error = path + ": malformed SVM file (expected a line starting with '" + key + "')";
      return false;
    }
    *value = line.substr(std::string(key).size());
    return true;
  };
  std::string h, w, b, weights;
  if (!value_of("window_height:", &h) || !value_of("window_width:", &w) || !value_of("b:", &b) ||
      !value_of("weights:", &weights))
    return false;
  try {
    svm->window_height = std::stoi(h);
    svm->window_width = std::stoi(w);
    svm->offset = std::stof(b);
  } catch (const std::exception&) {
    *error = path + ": malformed SVM file (window size or offset is not a number)";
    return false;
  }
  if (svm->window_height != 128 || svm->window_width != 64) {
    *error = path + ": SVM window must be 64x128 (PCL's HOG), got " +
             std::to_string(svm->window_width) + "x" + std::to_string(svm->window_height);
    return false;
  }
  const auto open = weights.find('['), close = weights.find(']');
  if (open == std::string::npos || close == std::string::npos || close < open) {
    *error = path + ": malformed SVM file (weights must be a [..] list)";
    return false;
  }
  std::stringstream list(weights.substr(open + 1, close - open - 1));
  for (std::string item; std::getline(list, item, ',');) {
    char* end = nullptr;
    const float v = std::strtof(item.c_str(), &end);
    if (end == item.c_str() || !std::isfinite(v)) {
      *error = path + ": malformed SVM file (weight " + std::to_string(svm->weights.size()) +
               " is not a number)";
      return false;
    }
    svm->weights.push_back(v);
  }
  constexpr std::size_t kPclHogLength = 3024;  // pcl::people::HOG on a 64×128 window
  if (svm->weights.size() != kPclHogLength) {
    *error = path + ": SVM has " + std::to_string(svm->weights.size()) +
             " weights, PCL's HOG needs " + std::to_string(kPclHogLength);
    return false;
  }
  return true;
}

class PclHogClassifier final : public HogClassifier {
 public:
  explicit PclHogClassifier(const SvmFile& svm) {
    classifier_.setSVM(svm.window_height, svm.window_width, svm.weights, svm.offset);
  }
  HogClassifierKind kind() const override { return HogClassifierKind::kPcl; }

  double Score(const RgbImage& image, const PersonCandidate& person) const override {
    const float pixel_height = person.bottom_px.y() - person.top_px.y();
    if (!(pixel_height > 0.0f) || image.empty()) return std::numeric_limits<double>::quiet_NaN();
    // The box PersonClassifier::evaluate reads; only that part of the image is copied, shifted by
    // whole pixels, so the result is the same as handing it the whole frame.
    const int height = int(std::floor(pixel_height * 128 / (0.75 * 128) + 0.5));
    const int width = int(std::floor(pixel_height * 64 / (0.75 * 128) + 0.5));
    const float xc = person.center_px.x(), yc = person.center_px.y();
    const int xmin = int(std::floor(xc - width / 2 + 0.5));
    const int ymin = int(std::floor(yc - height / 2 + 0.5));
    const int x0 = std::max(0, xmin), y0 = std::max(0, ymin);
    const int x1 = std::min(image.width - 1, xmin + width - 1);
    const int y1 = std::min(image.height - 1, ymin + height - 1);
    auto crop = pcl::make_shared<pcl::PointCloud<pcl::RGB>>();
    if (x1 < x0 || y1 < y0) {  // box outside the image: PCL would see a black patch
      crop->resize(1);
      crop->width = crop->height = 1;
      crop->at(0).r = crop->at(0).g = crop->at(0).b = 0;
    } else {
      crop->width = x1 - x0 + 1;
      crop->height = y1 - y0 + 1;
      crop->resize(std::size_t(crop->width) * crop->height);
      for (int v = y0; v <= y1; ++v) {
        for (int u = x0; u <= x1; ++u) {
          const std::uint8_t* px = image.At(u, v);
          pcl::RGB& q = (*crop)(u - x0, v - y0);
          q.r = px[0];
          q.g = px[1];
          q.b = px[2];
          q.a = 255;
        }
      }
      crop->width = x1 - x0 + 1;
      crop->height = y1 - y0 + 1;
    }
    return classifier_.evaluate(pixel_height, xc - float(x0), yc - float(y0), crop);
  }

 private:
  mutable pcl::people::PersonClassifier<pcl::RGB> classifier_;  // evaluate() is not const
};

}  // namespace

std::unique_ptr<HogClassifier> MakePclHogClassifier(const HogConfig& config, std::string* error) {
  SvmFile svm;
  if (!ParseSvmFile(config.svm_path, &svm, error)) return nullptr;
  return std::make_unique<PclHogClassifier>(svm);
}

}  // namespace pptrack
