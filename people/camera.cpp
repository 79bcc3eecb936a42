#include "people/camera.hpp"

#include <cmath>

#include "filters/validate.hpp"

namespace pptrack {

bool CameraIntrinsics::IsValid(std::string* error) const {
  if (!(fx > 0.0f) || !(fy > 0.0f) || !std::isfinite(fx) || !std::isfinite(fy))
    return Violation(error, "intrinsics fx > 0 and fy > 0");
  if (!std::isfinite(cx) || !std::isfinite(cy)) return Violation(error, "intrinsics cx, cy finite");
  if (width < 1 || height < 1) return Violation(error, "intrinsics width >= 1 and height >= 1");
  return true;
}

}  // namespace pptrack
