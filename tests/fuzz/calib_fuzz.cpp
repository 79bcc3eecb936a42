// Fuzz target: fixed-camera calibration files as `pptrack fixedcam --calib` reads them.
#include "pipeline/plugins/fixed_camera.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".yaml");
  std::vector<pptrack::CameraCalibration> cameras;
  std::string error;
  if (!pptrack::ReadCalibration(path, &cameras, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  for (const auto& c : cameras) {
    if (c.image.size() < 4 || c.image.size() != c.map.size())
      pptrack::fuzz::Broken("a camera with fewer than 4 pairs");
    if (!c.homography.ToMap(c.image[0]).allFinite())
      pptrack::fuzz::Broken("a non-finite map point");
  }
  return 0;
}
