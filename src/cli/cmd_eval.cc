// `pgff eval ate|rpe|kitti GT EST [...]`: trajectory metrics with evo's and the KITTI devkit's definitions
// (DESIGN.md section 4), and `pgff eval run` (cmd_eval_run.cc).
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/eval/kitti.h"
#include "pgff/eval/metrics.h"
#include "pgff/loaders/log_trajectory.h"

namespace pgff::cli {

namespace {

struct EvalArgs {
  std::string gt_path;
  std::string est_path;
  std::string format;  ///< empty: guessed per file
  std::string align;
  double delta = 1.0;
  std::string delta_unit = "f";
  bool all_pairs = false;
  double t_max_diff_s = 0.01;
  bool rotation = false;
  bool json = false;
  std::string bag;  ///< a log holding both trajectories (evo's bag mode): ref and est are topics
};

/// Reads one trajectory; notes repairs on stderr (stdout stays clean for --json).
Trajectory Load(const std::string& path, const std::string& format_name, const Context& ctx) {
  pgff::TrajectoryFormat format;
  if (format_name.empty()) {
    format = pgff::GuessFormat(path);
  } else if (const auto parsed = pgff::ParseFormat(format_name)) {
    format = *parsed;
  } else {
    throw InputError(fmt::format("--format: expected tum, kitti or euroc, found '{}'", format_name));
  }
  pgff::ReadReport report;
  Trajectory trajectory = pgff::ReadTrajectory(path, format, &report);
  if (trajectory.Empty()) throw InputError(fmt::format("{}: expected pose lines, found none", path));
  const std::size_t repaired = report.rotations_reorthonormalised + report.quaternions_renormalised;
  if (repaired > 0 && !ctx.quiet) {
    fmt::print(stderr, "pgff eval: note: {}: {} rotations were not orthonormal and were repaired\n", path,
               repaired);
  }
  if (report.repeated_stamps_dropped > 0 && !ctx.quiet) {
    fmt::print(stderr,
               "pgff eval: warning: {}: {} lines repeat the previous stamp (first: line {}); the first pose "
               "of each stamp is kept, as evo does\n",
               path, report.repeated_stamps_dropped, report.first_repeated_line);
  }
  return trajectory;
}

eval::Alignment AlignmentOrThrow(const std::string& name) {
  const auto alignment = eval::ParseAlignment(name);
  if (!alignment) throw InputError(fmt::format("--align: expected se3, sim3 or none, found '{}'", name));
  return *alignment;
}

struct Associated {
  Trajectory ref;
  Trajectory est;
  eval::Association association;
};

Associated LoadAssociated(const EvalArgs& args, const Context& ctx) {
  eval::AssociationOptions options;
  options.t_max_diff_s = args.t_max_diff_s;
  if (!options.Validate().empty()) {
    throw InputError(fmt::format("--t-max-diff: expected seconds >= 0, found {}", args.t_max_diff_s));
  }
  const bool from_log = !args.bag.empty();
  const Trajectory ref =
      from_log ? loaders::ReadLogTrajectory(args.bag, args.gt_path) : Load(args.gt_path, args.format, ctx);
  const Trajectory est =
      from_log ? loaders::ReadLogTrajectory(args.bag, args.est_path) : Load(args.est_path, args.format, ctx);
  eval::Association association = eval::Associate(ref, est, options);
  if (!association.Ok()) {
    throw InputError(fmt::format("{} and {}: {}", args.gt_path, args.est_path, association.failure));
  }
  return {eval::Subset(ref, association.ref_indices), eval::Subset(est, association.est_indices),
          std::move(association)};
}

std::string PairsLine(const eval::Association& association, const EvalArgs& args) {
  std::string line =
      fmt::format("{} by {}", association.Size(), eval::AssociationMethodName(association.method));
  if (association.method == eval::AssociationMethod::kStamps) {
    line += fmt::format(" (max |dt| {} s)", args.t_max_diff_s);
  }
  if (association.unmatched > 0) line += fmt::format(", {} poses unmatched", association.unmatched);
  return line;
}

nlohmann::json StatisticsJson(const eval::Statistics& stats) {
  return {{"rmse", stats.rmse}, {"mean", stats.mean}, {"median", stats.median},
          {"std", stats.std},   {"min", stats.min},   {"max", stats.max},
          {"n", stats.n}};
}

/// evo-like block: title, a few "label  value" lines, then the statistics in a column.
void PrintHuman(const std::string& title, const std::vector<std::pair<std::string, std::string>>& info,
                const eval::Statistics& stats) {
  fmt::print("{}\n", title);
  for (const auto& [label, value] : info) fmt::print("  {:<10} {}\n", label, value);
  for (const auto& [label, value] : {std::pair{"rmse", stats.rmse},
                                     {"mean", stats.mean},
                                     {"median", stats.median},
                                     {"std", stats.std},
                                     {"min", stats.min},
                                     {"max", stats.max}}) {
    fmt::print("  {:>10} {:.6f}\n", label, value);
  }
  fmt::print("  {:>10} {}\n", "n", stats.n);
}

void RunAte(const EvalArgs& args, Context& ctx) {
  const eval::Alignment alignment = AlignmentOrThrow(args.align);
  const Associated data = LoadAssociated(args, ctx);
  const eval::AteResult ate = eval::ComputeAte(data.ref, data.est, alignment);
  if (!ate.Ok()) throw InputError(fmt::format("{}: {}", args.est_path, ate.failure));
  if (args.json) {
    nlohmann::json out = StatisticsJson(ate.statistics);
    out["metric"] = "ape_translation_m";
    out["alignment"] = eval::AlignmentName(alignment);
    out["scale"] = ate.alignment.scale;
    fmt::print("{}\n", out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else {
    std::string aligned(eval::AlignmentDescription(alignment));
    if (alignment == eval::Alignment::kSim3) aligned += fmt::format(" (scale {:.6f})", ate.alignment.scale);
    PrintHuman("APE w.r.t. translation part (m)",
               {{"alignment", aligned}, {"pairs", PairsLine(data.association, args)}}, ate.statistics);
  }
  ctx.exit_code = 0;
}

eval::RpeOptions RpeOptionsOrThrow(const EvalArgs& args) {
  eval::RpeOptions options;
  options.delta = args.delta;
  options.all_pairs = args.all_pairs;
  if (args.delta_unit == "m") {
    options.delta_unit = eval::DeltaUnit::kMeters;
  } else if (args.delta_unit != "f") {
    throw InputError(fmt::format("--delta-unit: expected m or f, found '{}'", args.delta_unit));
  }
  if (const std::string problem = options.Validate(); !problem.empty())
    throw InputError("--delta: " + problem);
  return options;
}

void RunRpe(const EvalArgs& args, Context& ctx) {
  const eval::Alignment alignment = AlignmentOrThrow(args.align);
  const eval::RpeOptions options = RpeOptionsOrThrow(args);
  Associated data = LoadAssociated(args, ctx);
  const auto transform = eval::ComputeAlignment(data.ref, data.est, alignment);
  if (!transform)
    throw InputError(
        fmt::format("{}: {} is not determined", args.est_path, eval::AlignmentDescription(alignment)));
  if (alignment != eval::Alignment::kNone) data.est = eval::Transformed(data.est, *transform);
  const eval::RpeResult rpe = eval::ComputeRpe(data.ref, data.est, options);
  const bool metres = options.delta_unit == eval::DeltaUnit::kMeters;
  const std::string unit = metres ? "m" : (args.delta == 1.0 ? "frame" : "frames");
  if (rpe.pairs.empty()) {
    throw InputError(
        fmt::format("{}: no pose pairs {} {} apart (the estimate has {} poses, {:.3f} m of path)",
                    args.est_path, args.delta, unit, data.est.Size(), data.est.PathLengthM()));
  }
  const eval::Statistics& stats = args.rotation ? rpe.rotation : rpe.translation;
  if (args.json) {
    nlohmann::json out = StatisticsJson(stats);
    out["metric"] = args.rotation ? "rpe_rotation_deg" : "rpe_translation_m";
    out["alignment"] = eval::AlignmentName(alignment);
    out["delta"] = args.delta;
    out["delta_unit"] = args.delta_unit;
    fmt::print("{}\n", out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else {
    PrintHuman(
        args.rotation ? "RPE w.r.t. rotation angle (deg)" : "RPE w.r.t. translation part (m)",
        {{"alignment", std::string(eval::AlignmentDescription(alignment))},
         {"delta", fmt::format("{} {}, {} pairs", args.delta, unit, args.all_pairs ? "all" : "consecutive")},
         {"poses", PairsLine(data.association, args)}},
        stats);
  }
  ctx.exit_code = 0;
}

void RunKitti(const EvalArgs& args, Context& ctx) {
  eval::KittiOptions options;
  options.alignment = AlignmentOrThrow(args.align);
  const Trajectory gt = Load(args.gt_path, args.format, ctx);
  const Trajectory est = Load(args.est_path, args.format, ctx);
  const eval::KittiResult result = eval::EvaluateKitti(gt, est, options);
  if (!result.Ok())
    throw InputError(fmt::format("{} and {}: {}", args.gt_path, args.est_path, result.failure));
  if (result.segments.empty()) {
    throw InputError(
        fmt::format("{}: no segment of 100..800 m has both ends in the estimate ({:.1f} m of path)",
                    args.gt_path, gt.PathLengthM()));
  }
  if (args.json) {
    const nlohmann::json out = {{"t_err_percent", result.t_err_percent},
                                {"r_err_deg_per_100m", result.r_err_deg_per_100m},
                                {"ate_rmse", result.ate_rmse_m},
                                {"segments", result.segments.size()},
                                {"frames", result.frames},
                                {"alignment", eval::AlignmentName(options.alignment)},
                                {"scale", result.alignment.scale}};
    fmt::print("{}\n", out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else {
    fmt::print("KITTI odometry drift (devkit: segments of 100..800 m every 10 frames)\n");
    fmt::print("  {:<10} {}\n", "alignment", eval::AlignmentDescription(options.alignment));
    fmt::print("  {:<10} {} by frame ids, {} estimate frames without ground truth\n", "frames", result.frames,
               result.unmatched_frames);
    fmt::print("  {:<10} {}\n", "segments", result.segments.size());
    fmt::print("  {:>10} {:.6f} %\n  {:>10} {:.6f} deg/100 m\n  {:>10} {:.6f} m\n", "t_err",
               result.t_err_percent, "r_err", result.r_err_deg_per_100m, "ate_rmse", result.ate_rmse_m);
  }
  ctx.exit_code = 0;
}

using Runner = void (*)(const EvalArgs&, Context&);

void AddMetricCommand(CLI::App& eval_app, Context& ctx, const std::string& name,
                      const std::string& description, const std::string& default_align, Runner run) {
  CLI::App* sub = eval_app.add_subcommand(name, description);
  auto args = std::make_shared<EvalArgs>();
  args->align = default_align;
  sub->add_option("gt", args->gt_path, "reference (ground-truth) trajectory file (with --bag: its topic)");
  sub->add_option("est", args->est_path, "estimated trajectory file (with --bag: its topic)");
  if (name != "kitti") {
    sub->add_option(
           "--bag", args->bag,
           "read both trajectories from this log (ROS 1 / ROS 2 bag, MCAP), from the topics --ref and "
           "--est (PoseStamped, Odometry, TransformStamped, or /tf:PARENT.CHILD)")
        ->check(CLI::ExistingPath);
    sub->add_option("--ref", args->gt_path, "with --bag: the reference trajectory's topic");
    sub->add_option("--est", args->est_path, "with --bag: the estimated trajectory's topic");
  }
  sub->add_option(
      "--format", args->format,
      "tum|kitti|euroc (default: guessed from the first line: 8 fields tum, 12/13 kitti, commas euroc)");
  sub->add_option("--align", args->align, "se3|sim3|none (Umeyama on positions)")->capture_default_str();
  sub->add_flag("--json", args->json, "print the result as JSON");
  if (name != "kitti") {
    sub->add_option("--t-max-diff", args->t_max_diff_s, "largest stamp difference of a pair, s")
        ->capture_default_str();
  }
  if (name == "rpe") {
    sub->add_option("--delta", args->delta, "distance of the poses of a pair")->capture_default_str();
    sub->add_option("--delta-unit", args->delta_unit, "m (metres along the estimate's path) or f (frames)")
        ->capture_default_str();
    sub->add_flag("--all-pairs", args->all_pairs, "every pose starts a pair (default: consecutive pairs)");
    sub->add_flag("--rot", args->rotation, "rotation part in degrees instead of translation part in metres");
  }
  sub->callback([&ctx, args, run] {
    if (args->gt_path.empty() || args->est_path.empty()) {
      throw InputError(args->bag.empty()
                           ? "expected two trajectory files: GT EST"
                           : "--bag: expected the topics of both trajectories: --ref TOPIC --est TOPIC");
    }
    run(*args, ctx);
  });
}

}  // namespace

void AddEvalCommand(CLI::App& app, Context& ctx) {
  CLI::App* eval_app = app.add_subcommand("eval", "trajectory metrics (evo- and KITTI-devkit-compatible)");
  eval_app->require_subcommand(1);
  AddMetricCommand(*eval_app, ctx, "ate", "absolute trajectory error (APE, translation part)", "se3", RunAte);
  AddMetricCommand(*eval_app, ctx, "rpe", "relative pose error over a delta in frames or metres", "none",
                   RunRpe);
  AddMetricCommand(*eval_app, ctx, "kitti", "KITTI devkit segment drift (t_err %, r_err deg/100 m) and ATE",
                   "sim3", RunKitti);
  AddEvalRunCommand(*eval_app, ctx);
  AddEvalDriftFitCommand(*eval_app, ctx);
}

}  // namespace pgff::cli
