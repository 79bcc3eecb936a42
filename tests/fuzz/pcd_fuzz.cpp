// Fuzz target: a PCD file as `pptrack detect` / `track` read it (LoadPcdFrame: header checks, then
// PCL's reader, then the finite-point check).
#include <pcl/console/print.h>

#include <cmath>

#include "pipeline/io/pcd_source.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // as the tool does
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".pcd");
  pptrack::fuzz::KeepInput(data, size);
  pptrack::Frame frame;
  std::string error;
  if (!pptrack::LoadPcdFrame(path, pptrack::CameraIntrinsics{}, &frame, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  if (!frame.cloud || frame.cloud->empty()) pptrack::fuzz::Broken("a loaded frame has no points");
  std::size_t finite = 0;
  for (const auto& p : *frame.cloud)
    finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  if (finite == 0) pptrack::fuzz::Broken("a loaded frame has no finite point");
  if (frame.intrinsics.width <= 0 || frame.intrinsics.height <= 0)
    pptrack::fuzz::Broken("a loaded frame has an empty image size");
  return 0;
}
