// `pgff demo [--out DIR]`: the embedded default. Simulates a 65 s drive through the aliased campus world
// at vehicle speed (streets between identical blocks, one revisit of the start at ~55 s; HDL-32E,
// 3DM-GX3-25 IMU), runs `pgff run
// --method pgff --loop deferred` on it (results folder with map.ply, loops.csv), writes the visual report
// (`pgff report`) and prints where everything is and the headline numbers: ATE before and after loop
// closure, loops committed (true/false by `pgff eval run`'s 2 m / 5 deg rule, written to eval.json) and
// frames per second.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "commands.h"
#include "pgff/app/evaluate_run.h"
#include "pgff/app/progress.h"
#include "pgff/common/version.h"
#include "pgff/loaders/sim_writer.h"
#include "pgff/render/report.h"
#include "pgff/sim/sequence.h"
#include "run_command.h"

namespace pgff::cli {

namespace {

double Ate(const nlohmann::json& metrics) {
  return metrics.contains("ate_se3_m") ? metrics["ate_se3_m"]["rmse"].get<double>() : std::nan("");
}

// The headline numbers: ATE of the odometry and after loop closure (run.json), loops committed and how
// many of them are true (eval.json), frames per second.
void PrintHeadline(const nlohmann::json& manifest, const nlohmann::json& eval) {
  const nlohmann::json empty = nlohmann::json::object();
  const nlohmann::json& odometry =
      manifest.contains("metrics_odometry") ? manifest["metrics_odometry"] : empty;
  const nlohmann::json& final_metrics = manifest.contains("metrics") ? manifest["metrics"] : empty;
  const nlohmann::json& loops = eval["loops"];
  fmt::print("pgff demo: {:.0f} m walked; ATE {:.4f} m before loop closure (odometry), {:.4f} m after\n",
             odometry.value("path_length_m", 0.0), Ate(odometry), Ate(final_metrics));
  const int revisits = loops["revisit_events"].get<int>();
  fmt::print(
      "pgff demo: {} loops committed ({} true, {} false by the 2 m / 5 deg rule; {} of {} revisits "
      "found){}\n",
      loops["committed"].get<int>(), loops["true_positives"].get<int>(), loops["false_positives"].get<int>(),
      loops["events_found"].get<int>(), revisits,
      revisits == 0 ? "; the sequence revisits no place, so there is no loop to close" : "");
  const double seconds = manifest["wall_time_s"].get<double>();
  const double frames = manifest["counts"]["frames"].get<double>();
  fmt::print("pgff demo: {:.0f} frames in {:.1f} s: {:.1f} frames/s\n", frames, seconds,
             frames / std::max(seconds, 1e-9));
}

void RunDemo(const std::string& out, Context& ctx) {
  const std::filesystem::path dir(out);
  sim::SimulationParams params;
  // The issue asks for a corridor stretch and a loop. The mixed world has the corridor but its walk never
  // returns (the demo showed 0 loops); the campus drive revisits its start, and its streets between
  // blocks are the corridor-like, aliased part where deferred commitment matters. Same sequence as the
  // quick bench suite's campus-v1-65s.
  params.world = "campus";
  params.motion = sim::MotionKind::kVehicle;
  params.world_params.vehicle_mode = true;
  params.sensor = "hdl32";
  params.duration_s = 65.0;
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
  RunRequest run;
  run.input = (dir / "sequence").string();
  run.method = "pgff";
  run.loop = "deferred";
  run.out = (dir / "results").string();
  const nlohmann::json manifest = RunCommand(run, ctx);
  const nlohmann::json eval = EvaluateRunFolder({run.out, run.input, "", 5.0, 30.0});  // eval.json
  render::ReportOptions report_options;
  report_options.quiet = ctx.quiet;
  const render::ReportSummary report = render::WriteReport(run.out, report_options);
  fmt::print(
      "pgff demo: sequence in {}, results (trajectories, map.ply, loops.csv, frames.csv, run.json) in {}\n",
      (dir / "sequence").string(), run.out);
  fmt::print("pgff demo: report with {} figures: {}\n", report.figures.size(), report.html.string());
  PrintHeadline(manifest, eval);
}

}  // namespace

void AddDemoCommand(CLI::App& app, Context& ctx) {
  CLI::App* demo = app.add_subcommand(
      "demo", "simulate a 65 s campus drive with a loop, map it with pgff, write the report");
  auto out = std::make_shared<std::string>("pgff_demo");
  demo->add_option("--out", *out, "output folder")->capture_default_str();
  demo->callback([&ctx, out] { RunDemo(*out, ctx); });
}

}  // namespace pgff::cli
