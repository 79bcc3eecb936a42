// pptrack: the command line. Each subcommand lives in its own file.
#include <pcl/console/print.h>

#include <algorithm>
#include <iostream>

#include "pipeline/stop.hpp"
#include "tools/cli_common.hpp"
#include "tools/config_file.hpp"

int main(int argc, char** argv) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // pptrack reports errors itself
  CLI::App app{"pptrack: people detection and tracking on RGB-D point clouds"};
  app.require_subcommand(1);
  int exit_code = 0;
  pptrack::cli::AddDetectCommand(&app, &exit_code);
  pptrack::cli::AddSampleCommand(&app, &exit_code);
  pptrack::cli::AddTrackCommand(&app, &exit_code);
  pptrack::cli::AddEvalCommand(&app, &exit_code);
  pptrack::cli::AddPlanCommand(&app, &exit_code);
  pptrack::cli::AddSimulateCommand(&app, &exit_code);
  pptrack::cli::AddRecordCommand(&app, &exit_code);
  pptrack::cli::AddBagCommand(&app, &exit_code);
  pptrack::cli::AddBenchCommand(&app, &exit_code);
  pptrack::cli::AddConfigCommand(&app, &exit_code);
  pptrack::cli::AddReportCommand(&app, &exit_code);
  pptrack::cli::AddThermalCommand(&app, &exit_code);
  pptrack::cli::AddFixedCamCommand(&app, &exit_code);
  pptrack::cli::AddSurveilCommands(&app, &exit_code);
  // `track --config FILE`: the file's settings become flags placed before the user's own, so the
  // command line overrides the file.
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string error;
  if (!pptrack::cli::ExpandConfig(app, "track", &args, &error)) {
    std::cerr << "pptrack track: " << error << "\n";
    return 2;
  }
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  // SIGINT, SIGTERM, SIGHUP: every command ends its loop after the item in hand, with what it
  // wrote complete, and exits 128 + the signal; a second signal ends the process at once.
  const pptrack::StopOnSignals stop_on_signals;
  const std::string command = args.empty() ? "" : args.back();
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    // --help: 0; a bad flag or value: 2, the usage error every subcommand returns.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {  // a defect: one line, not an abort
    std::cerr << "pptrack " << command << ": internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "pptrack " << command << ": internal error (an unknown exception)\n";
    return 1;
  }
  if (pptrack::StopRequested() && exit_code != 128 + pptrack::StopSignal()) {
    std::cerr << "pptrack " << command << ": stopped by "
              << pptrack::StopSignalName(pptrack::StopSignal())
              << "; what it wrote is complete up to there\n";
    return 128 + pptrack::StopSignal();
  }
  return exit_code;
}
