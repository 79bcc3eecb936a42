// Fuzz target: MOTChallenge gt.txt as `pptrack fixedcam eval` reads it.
#include <cmath>

#include "pipeline/report/mot_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".txt");
  std::map<int, std::vector<pptrack::ImageBox>> truth;
  std::string error;
  if (!pptrack::ReadMotChallengeBoxes(path, &truth, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  return 0;
}
