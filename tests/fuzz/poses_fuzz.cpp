// Fuzz target: a TUM trajectory (`pptrack track --poses FILE`).
#include <cmath>

#include "pipeline/io/tum_source.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".txt");
  std::vector<std::pair<double, Eigen::Isometry3f>> poses;
  std::string error;
  if (!pptrack::ReadTumPoses(path, &poses, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  for (const auto& [t, T] : poses) {
    if (!std::isfinite(t) || !T.matrix().allFinite()) pptrack::fuzz::Broken("a non-finite pose");
    const float orthogonality =
        (T.linear() * T.linear().transpose() - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality > 1e-3f) pptrack::fuzz::Broken("a rotation that is not orthonormal");
  }
  return 0;
}
