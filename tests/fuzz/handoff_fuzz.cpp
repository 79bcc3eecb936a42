// Fuzz target: the MQTT payloads of cooperative surveillance — hand-offs as the robot receives
// them, detections and tag fixes as the control centre receives them. Every input goes to all
// three parsers.
#include <cmath>

#include "pipeline/surveil/surveillance.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

void CheckModel(const pptrack::ColorHistogram& model) {
  double sum = 0;
  for (float b : model.bins) {
    if (!(b >= 0)) pptrack::fuzz::Broken("a negative bin");
    sum += b;
  }
  if (std::abs(sum - 1) > 2e-3) pptrack::fuzz::Broken("a model that does not sum to 1");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  pptrack::HandOff h;
  if (pptrack::HandOffFromJson(text, &h, &error)) {
    if (!std::isfinite(h.t) || !h.xy.allFinite()) pptrack::fuzz::Broken("a non-finite hand-off");
    CheckModel(h.model);
    // A message it accepts survives being sent again.
    pptrack::HandOff again;
    if (!pptrack::HandOffFromJson(pptrack::HandOffToJson(h), &again, &error))
      pptrack::fuzz::Broken("its own hand-off refused");
  } else if (error.empty()) {
    pptrack::fuzz::Broken("hand-off: false without an error message");
  }
  error.clear();
  pptrack::SightingsMessage m;
  if (pptrack::SightingsFromJson(text, &m, &error)) {
    if (!std::isfinite(m.t)) pptrack::fuzz::Broken("a non-finite detections time");
    for (const auto& s : m.sightings) {
      if (!s.xy.allFinite() || !(s.box.width > 0) || !(s.box.height > 0))
        pptrack::fuzz::Broken("a sighting without a finite place or a positive box");
      CheckModel(s.model);
    }
    pptrack::SightingsMessage again;
    if (!pptrack::SightingsFromJson(pptrack::SightingsToJson(m), &again, &error))
      pptrack::fuzz::Broken("its own detections refused");
  } else if (error.empty()) {
    pptrack::fuzz::Broken("detections: false without an error message");
  }
  error.clear();
  pptrack::TagFix f;
  if (pptrack::TagFixFromJson(text, &f, &error)) {
    if (!std::isfinite(f.t) || !f.xy.allFinite() || f.tag.empty())
      pptrack::fuzz::Broken("a tag fix without a finite time and place or a name");
  } else if (error.empty()) {
    pptrack::fuzz::Broken("tag: false without an error message");
  }
  return 0;
}
