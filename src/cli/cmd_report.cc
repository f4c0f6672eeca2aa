// `pgff report DIR [--gt FILE] [--out DIR]`: every figure the results folder has data for and
// report.html (summary table and captions), readable offline.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "commands.h"
#include "pgff/common/error.h"
#include "pgff/render/report.h"

namespace pgff::cli {

void AddReportCommand(CLI::App& app, Context& ctx) {
  struct Args {
    std::string dir, gt, out;
    int supersample = 2;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("report", "render every figure and report.html");
  sub->add_option("dir", args->dir, "results folder of pgff run")->required();
  sub->add_option("--gt", args->gt,
                  "ground truth trajectory (TUM or KITTI) instead of the one the run names");
  sub->add_option("--out", args->out, "report folder (default DIR/report)");
  sub->add_option("--supersample", args->supersample, "antialiasing factor of rendered panels (1-4)");
  sub->callback([args, &ctx] {
    render::ReportOptions options;
    if (!args->gt.empty()) options.gt = args->gt;
    options.out_dir = args->out;
    options.supersample = args->supersample;
    options.quiet = ctx.quiet;
    const render::ReportSummary summary = render::WriteReport(args->dir, options);
    if (!ctx.quiet) {
      for (const auto& [name, why] : summary.skipped) fmt::print("pgff report: skipped {}: {}\n", name, why);
      fmt::print("pgff report: {} figures, {}\n", summary.figures.size(), summary.html.string());
    }
    ctx.exit_code = 0;
  });
}

}  // namespace pgff::cli
