// Fuzz target: hand-off messages as the robot receives them (MQTT payloads).
#include <cmath>

#include "pipeline/surveillance.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pptrack::HandOff h;
  std::string error;
  if (!pptrack::HandOffFromJson(text, &h, &error)) {
    if (error.empty()) pptrack::fuzz::Broken("false without an error message");
    return 0;
  }
  if (!std::isfinite(h.t) || !h.xy.allFinite()) pptrack::fuzz::Broken("a non-finite hand-off");
  double sum = 0;
  for (float b : h.model.bins) {
    if (!(b >= 0)) pptrack::fuzz::Broken("a negative bin");
    sum += b;
  }
  if (std::abs(sum - 1) > 2e-3) pptrack::fuzz::Broken("a model that does not sum to 1");
  // A message it accepts survives being sent again.
  pptrack::HandOff again;
  if (!pptrack::HandOffFromJson(pptrack::HandOffToJson(h), &again, &error))
    pptrack::fuzz::Broken("its own message refused");
  return 0;
}
