#include "people/camera.hpp"

#include <cmath>

namespace pptrack {

bool CameraIntrinsics::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("Violated constraint: ") + what;
    return false;
  };
  if (!(fx > 0.0f) || !(fy > 0.0f) || !std::isfinite(fx) || !std::isfinite(fy))
    return fail("intrinsics fx > 0 and fy > 0");
  if (!std::isfinite(cx) || !std::isfinite(cy)) return fail("intrinsics cx, cy finite");
  if (width < 1 || height < 1) return fail("intrinsics width >= 1 and height >= 1");
  return true;
}

}  // namespace pptrack
