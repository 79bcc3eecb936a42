// Fuzz target: a settings file as the library reads it (LoadSettingsFile: the YAML sections,
// each key's parser, a key given twice), then resolved as a run would (Settings::Resolve) — the
// reader any caller uses without the command line (`pptrack track --config` goes through it too).
#include "pipeline/settings.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".yaml");
  pptrack::Settings settings;
  std::string error;
  if (!pptrack::LoadSettingsFile(path, &settings, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  pptrack::TrackingConfig config;
  if (!settings.Resolve(&config, &error) && error.empty())
    pptrack::fuzz::Broken("Resolve refused without an error message");
  return 0;
}
