// Fuzz target: Pascal VOC annotations as `pptrack thermal detect` reads them.
#include <cmath>

#include "people/thermal_detect.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".xml");
  std::vector<pptrack::ImageBox> boxes;
  std::string error;
  if (!pptrack::ReadVocBoxes(path, "person", &boxes, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  for (const auto& b : boxes)
    if (!(b.width > 0) || !(b.height > 0)) pptrack::fuzz::Broken("a box without extent");
  return 0;
}
