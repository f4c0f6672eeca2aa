// `pgff demo [--out DIR]`: the embedded default. Simulates a 60 s walk through the mixed world (open
// area, a corridor with a featureless stretch, open area; HDL-32E, 3DM-GX3-25 IMU), runs `pgff run
// --method pgff --loop deferred` on it (results folder with map.ply, loops.csv), writes the visual report
// (`pgff report`) and prints where everything is and the headline numbers.
#include <fmt/format.h>

#include <filesystem>

#include "commands.h"
#include "pgff/app/progress.h"
#include "pgff/common/version.h"
#include "pgff/loaders/sim_writer.h"
#include "pgff/render/report.h"
#include "pgff/sim/sequence.h"
#include "run_command.h"

namespace pgff::cli {

namespace {

void RunDemo(const std::string& out, Context& ctx) {
  const std::filesystem::path dir(out);
  sim::SimulationParams params;
  params.world = "mixed";
  params.sensor = "hdl32";
  params.duration_s = 60.0;
  params.seed = 1;
  sim::SequenceSimulator simulator(params);
  {
    ProgressOptions progress_options;
    progress_options.enabled = !ctx.quiet;
    ProgressReporter progress("demo: simulate", simulator.NumFrames(), progress_options);
    loaders::SimWriteOptions write_options;
    write_options.generator = fmt::format("pgff {} demo", VersionString());
    loaders::WriteSimulation(simulator, dir / "sequence", write_options,
                             [&progress](std::size_t done) { progress.Update(done); });
  }
  RunOptions run;
  run.input = (dir / "sequence").string();
  run.method = "pgff";
  run.loop = "deferred";
  run.out = (dir / "results").string();
  const nlohmann::json manifest = RunCommand(run, ctx);
  render::ReportOptions report_options;
  report_options.quiet = ctx.quiet;
  const render::ReportSummary report = render::WriteReport(run.out, report_options);
  fmt::print("pgff demo: sequence in {}, results (trajectories, map.ply, loops.csv, frames.csv, run.json) in {}\n",
             (dir / "sequence").string(), run.out);
  fmt::print("pgff demo: report with {} figures: {}\n", report.figures.size(), report.html.string());
  if (manifest.contains("metrics") && manifest["metrics"].contains("ate_se3_m")) {
    fmt::print("pgff demo: {} m walked; ATE {:.3f} m; {:.1f} frames/s\n",
               manifest["metrics"].value("path_length_m", 0.0), manifest["metrics"]["ate_se3_m"]["rmse"].get<double>(),
               manifest["counts"]["frames"].get<double>() / manifest["wall_time_s"].get<double>());
  }
}

}  // namespace

void AddDemoCommand(CLI::App& app, Context& ctx) {
  CLI::App* demo = app.add_subcommand("demo", "simulate a 60 s sequence, map it with pgff, write the report");
  auto out = std::make_shared<std::string>("pgff_demo");
  demo->add_option("--out", *out, "output folder")->capture_default_str();
  demo->callback([&ctx, out] { RunDemo(*out, ctx); });
}

}  // namespace pgff::cli
