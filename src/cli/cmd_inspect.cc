// `pgff inspect INPUT [--format F] [--frames A:B] [--json]`: what a loader sees before any processing
// (data_loaders/include/pgff/loaders/inspect.h). When a bad record stops the reading, the report of the
// frames before it is still printed, then the error, and the exit code is 2.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "commands.h"
#include "pgff/app/progress.h"
#include "pgff/common/error.h"
#include "pgff/loaders/inspect.h"
#include "pgff/loaders/open_sequence.h"

namespace pgff::cli {

namespace {

struct InspectArgs {
  std::string input;
  std::string format = "auto";
  std::string frames;
  bool json = false;
  bool synthesize_time = false;
  std::string kitti_raw_imu = "xyz";
  std::string point_time_unit = "auto";
};

void RunInspect(const InspectArgs& args, Context& ctx) {
  loaders::LoaderOptions options;
  options.synthesize_point_time = args.synthesize_time;
  options.kitti_raw_imu_axes = args.kitti_raw_imu;
  options.point_time_unit = args.point_time_unit;
  auto source =
      loaders::OpenSequence(args.input, args.format, loaders::FrameRange::Parse(args.frames), options);
  ProgressOptions progress_options;
  progress_options.enabled = !ctx.quiet;
  ProgressReporter progress("inspect", source->Info().num_frames.value_or(0), progress_options);
  const loaders::InspectReport report =
      loaders::InspectSequence(*source, [&progress](std::size_t done) { progress.Update(done); });
  progress.Finish();
  if (args.json) {
    fmt::print("{}\n", loaders::InspectToJson(report).dump(2));
  } else {
    fmt::print("{}", loaders::FormatInspectText(report));
  }
  if (!report.stopped.empty()) throw InputError(report.stopped);
  ctx.exit_code = 0;
}

}  // namespace

void AddInspectCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* sub =
      app.add_subcommand("inspect", "show what a loader sees in an input, and what to check before mapping");
  sub->add_option("INPUT", args->input, "sequence folder")->required();
  sub->add_option("--format", args->format, "input format")
      ->check(CLI::IsMember(loaders::SequenceFormats()))
      ->capture_default_str();
  sub->add_option("--frames", args->frames, "frames A:B (half-open; either side may be left out)");
  sub->add_flag("--json", args->json, "print the report as JSON");
  sub->add_flag("--synthesize-time", args->synthesize_time,
                "KITTI / bin-dir: per-point time from the azimuth (clockwise spin)");
  sub->add_option("--kitti-raw-imu", args->kitti_raw_imu, "KITTI raw IMU axes: xyz (body) or flu")
      ->check(CLI::IsMember({"xyz", "flu"}))
      ->capture_default_str();
  sub->add_option("--point-time-unit", args->point_time_unit, "PLY/PCD per-point time unit: auto|s|ms|us|ns")
      ->check(CLI::IsMember({"auto", "s", "ms", "us", "ns"}))
      ->capture_default_str();
  sub->callback([args, &ctx] { RunInspect(*args, ctx); });
}

}  // namespace pgff::cli
