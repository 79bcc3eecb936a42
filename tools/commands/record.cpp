// `pptrack record`: an OpenNI2 device into an .oni recording (issue 25).
#include <iostream>

#include "pipeline/io/openni2_record.hpp"
#include "pipeline/stop.hpp"
#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

struct RecordArgs {
  std::string input, out;
  int frames = 0;
  double timeout_s = 10.0;
};

int RunRecord(const RecordArgs& a) {
  if (a.input != "openni2" && a.input.rfind("openni2:", 0) != 0) {
    std::cerr << "pptrack record: " << a.input
              << ": not openni2[:URI] (only OpenNI2 devices record)\n";
    return 2;
  }
  const std::string uri = a.input.size() > 8 ? a.input.substr(8) : std::string();
  const OniRecording r = RecordOni(uri, a.out, a.frames, a.timeout_s);
  if (r.frames > 0 || r.error.empty())
    std::cerr << "pptrack record: " << r.frames << " frame(s) of " << a.input << " in " << a.out
              << "\n";
  if (!r.error.empty()) {
    std::cerr << "pptrack record: " << r.error << "\n";
    return 1;
  }
  if (r.stopped) {
    std::cerr << "pptrack record: stopped by " << StopSignalName(StopSignal())
              << "; the recording holds the frames above\n";
    return 128 + StopSignal();
  }
  return 0;
}

}  // namespace

void AddRecordCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd = app->add_subcommand(
      "record", "Record an OpenNI2 device's depth and colour streams into an .oni file");
  cmd->add_option("input", args->input, "openni2 (the first device) or openni2:URI")->required();
  cmd->add_option("out", args->out, "the .oni file to write (track plays it: openni2:OUT.oni)")
      ->required();
  cmd->add_option("--frames", args->frames, "depth frames to record (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--timeout", args->timeout_s,
                  "seconds without a frame after which the device counts as gone")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code] { *exit_code = RunRecord(*args); });
}

}  // namespace pptrack::cli
