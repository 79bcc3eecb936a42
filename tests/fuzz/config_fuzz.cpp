// Fuzz target: `pptrack track --config FILE` — the YAML file turned into flags (ConfigTokens),
// parsed by the track command's own options, and checked by the command as a run would be. The
// source named on the command line is invalid on purpose, so a run stops right after the
// configuration has been validated and before anything is written.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "tests/fuzz/fuzz_input.hpp"
#include "tools/cli_common.hpp"
#include "tools/config_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::cerr.rdbuf(nullptr);  // the command's error lines; sanitizer reports still go to stderr
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".yaml");
  CLI::App app{"pptrack"};
  app.require_subcommand(1);
  int exit_code = 0;
  pptrack::cli::AddTrackCommand(&app, &exit_code);
  std::vector<std::string> args = {"track", "--config", path, "sim:normal?frames=0"};
  std::string error;
  if (!pptrack::cli::ExpandConfig(app, "track", &args, &error)) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);  // values of the wrong type or out of an option's range: CLI11's error
  } catch (const CLI::ParseError&) {
    return 0;
  }
  // 2: a setting rejected by a config struct's validation; 1: the (invalid) source.
  if (exit_code != 1 && exit_code != 2) pptrack::fuzz::Broken("track ran on an invalid source");
  return 0;
}
