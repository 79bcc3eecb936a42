// Fuzz target: groundtruth_rect.txt as `pptrack thermal track | eval` read it.
#include <cmath>

#include "pipeline/io/image_sequence.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".txt");
  std::vector<pptrack::ImageBox> boxes;
  std::string error;
  if (!pptrack::ReadGroundTruthRects(path, &boxes, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  for (const auto& b : boxes)
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.width) ||
        !std::isfinite(b.height))
      pptrack::fuzz::Broken("a box that is not finite");
  return 0;
}
