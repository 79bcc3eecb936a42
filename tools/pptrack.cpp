// pptrack: the command line. Each subcommand lives in its own file.
#include <pcl/console/print.h>

#include "tools/cli_common.hpp"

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
  pptrack::cli::AddBenchCommand(&app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return exit_code;
}
