// Fuzz target: tracks_mot.csv as `pptrack eval` reads it.
#include <cmath>

#include "pipeline/report/mot_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".csv");
  std::vector<pptrack::MotObject> objects;
  std::string error;
  if (!pptrack::ReadTracksCsv(path, &objects, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  for (const auto& o : objects)
    if (o.frame < 0 || !o.position.allFinite()) pptrack::fuzz::Broken("a bad track row");
  return 0;
}
