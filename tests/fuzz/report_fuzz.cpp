// Fuzz target: tracks.jsonl as `pptrack report` reads it (WriteRunReport over a run folder that
// holds only it): any line, any type where a number belongs.
#include <filesystem>

#include "pipeline/report/report.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const std::string input = pptrack::fuzz::WriteInput(data, size, ".jsonl");
  const fs::path dir = input + ".run";
  std::error_code ec;
  fs::create_directories(dir, ec);
  fs::copy_file(input, dir / "tracks.jsonl", fs::copy_options::overwrite_existing, ec);
  pptrack::RunSummary summary;
  std::string error;
  if (!pptrack::WriteRunReport(dir.string(), (dir / "report.html").string(), &summary, &error))
    pptrack::fuzz::CheckError(error, dir.string());
  else if (summary.frames < 1)
    pptrack::fuzz::Broken("a report of no frame");
  return 0;
}
