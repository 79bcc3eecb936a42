// `pptrack report DIR`: a tracking run's outputs as one self-contained HTML page.
#include "pipeline/report/report.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "tools/cli_common.hpp"

namespace pptrack::cli {
namespace {

struct ReportArgs {
  std::string dir;
  std::string out;  // default DIR/report.html
};

int RunReport(const ReportArgs& a) {
  const std::string out =
      a.out.empty() ? (std::filesystem::path(a.dir) / "report.html").string() : a.out;
  RunSummary s;
  std::string error;
  if (!WriteRunReport(a.dir, out, &s, &error)) {
    std::cerr << "pptrack report: " << error << "\n";
    return 1;
  }
  std::printf("report: %d frames (%d failed), %d %s, target kept %.1f %%", s.frames,
              s.failed_frames, s.people, s.people == 1 ? "person" : "people", 100 * s.target_kept);
  if (s.mot) std::printf(", MOTA %.3f IDF1 %.3f", s.mot->mota, s.mot->idf1);
  if (s.latency)
    std::printf(", live: latency median %.1f ms, %ld dropped", s.latency->median_ms,
                s.dropped_frames);
  std::printf(", %d images\n", s.images);
  for (const std::string& m : s.missing) std::printf("  without %s\n", m.c_str());
  if (s.unreadable_lines)
    std::printf("  %d line(s) of tracks.jsonl are not a frame and were left out\n",
                s.unreadable_lines);
  std::printf("report: %s\n", std::filesystem::absolute(out).c_str());
  return 0;
}

}  // namespace

void AddReportCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app->add_subcommand(
      "report", "One self-contained HTML page of a track run: summary, timings, plots, frames");
  cmd->add_option("dir", args->dir, "output directory of pptrack track")->required();
  cmd->add_option("--out", args->out, "the HTML file (default DIR/report.html)");
  cmd->callback([args, exit_code] { *exit_code = RunReport(*args); });
}

}  // namespace pptrack::cli
