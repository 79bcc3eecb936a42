// Fuzz target: the values given as text on the command line — a `sim:SCENARIO?seed=..&frames=..`
// source and the number lists of --ground / --intrinsics / --from / --to.
#include <cmath>
#include <string>

#include "pipeline/settings.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string name, error;
  pptrack::SimOptions options;
  if (pptrack::ParseSimSpec(text, &name, &options, &error)) {
    if (options.frames < 0) pptrack::fuzz::Broken("a sim spec with negative frames");
  } else if (error.empty()) {
    pptrack::fuzz::Broken("false without an error message");
  }
  for (std::size_t count : {2, 4}) {
    const auto v = pptrack::ParseNumberList(text, count);
    if (v && v->size() != count) pptrack::fuzz::Broken("a number list of the wrong length");
    if (v)
      for (float x : *v)
        if (!std::isfinite(x)) pptrack::fuzz::Broken("a non-finite number in a list");
  }
  return 0;
}
