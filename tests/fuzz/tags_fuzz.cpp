// Fuzz target: tag streams (t, tag, x, y) as the control centre reads them.
#include <cmath>

#include "pipeline/surveil/surveillance.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".txt");
  std::vector<pptrack::TagFix> fixes;
  std::string error;
  if (!pptrack::ReadTagStream(path, &fixes, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    if (!std::isfinite(fixes[i].t) || !fixes[i].xy.allFinite() || fixes[i].tag.empty())
      pptrack::fuzz::Broken("a fix that is not finite or has no tag");
    if (i > 0 && fixes[i].t < fixes[i - 1].t) pptrack::fuzz::Broken("time going back");
  }
  return 0;
}
