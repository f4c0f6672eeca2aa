// `pgff bench --suite paper-sim|quick --out DIR [--runs N] [--methods LIST] [--sequences LIST] [--threads
// N]`: the experiment suite of the paper's tables on simulated sequences (issue 9; suites in
// include/pgff/experiments/suite.h, the folder layout in pgff/experiments/bench_runner.h, the tables in
// include/pgff/experiments/tables.h). Resumable: run the same command again after an interruption.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "commands.h"
#include "pgff/app/evaluate_run.h"
#include "pgff/experiments/bench_runner.h"
#include "pgff/experiments/suite.h"
#include "run_command.h"

namespace pgff::cli {

void AddBenchCommand(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<experiments::BenchOptions>();
  CLI::App* sub =
      app.add_subcommand("bench", "the experiment suite of the paper's tables on simulated sequences");
  std::vector<std::string> methods;
  for (const experiments::MethodSpec& m : experiments::MethodCatalogue("pgff")) methods.push_back(m.name);
  sub->add_option("--suite", o->suite, fmt::format("{}", fmt::join(experiments::SuiteNames(), "|")))
      ->required();
  sub->add_option("--out", o->out, "output folder (sequences, runs, tables); reused to resume")->required();
  sub->add_option("--runs", o->runs, "runs per method (default: the suite's, paper-sim 5, quick 2)");
  sub->add_option("--methods", o->methods,
                  fmt::format("methods to run, comma separated: {}", fmt::join(methods, ",")))
      ->delimiter(',');
  sub->add_option("--sequences", o->sequences,
                  "sequences to run, by name or type (corridor, open, mixed, kitti, campus)")
      ->delimiter(',');
  sub->add_option("--threads", o->threads,
                  "threads of each run and of the ray caster (results do not depend on it)")
      ->capture_default_str();
  sub->add_option("--jobs", o->jobs,
                  "runs at a time, each in its own process (with --threads 1, one per core); tables do not "
                  "depend on it")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  sub->add_option("--duration", o->duration_s, "shorten every sequence to this many seconds (smoke tests)");
  sub->add_option(
      "--shared-data", o->shared_data,
      "folder with trajectories/kitti_gt/NN.txt (default: $PGFF_SHARED_DATA_DIR, else the build's)");
  sub->add_flag("--keep-maps", o->keep_maps, "keep map.ply of every run (default: only the report run's)");
  sub->add_flag("--drop-sequences", o->drop_sequences,
                "delete each sequence once its runs are done (not the report sequence): bounds the disk");
  sub->callback([o, &ctx] {
    o->quiet = ctx.quiet;
    // In-process runs print what `pgff run` prints and are evaluated as `pgff eval run` does.
    o->run = [&ctx](const RunRequest& request, bool quiet) {
      Context run_ctx = ctx;
      run_ctx.quiet = quiet;
      return RunCommand(request, run_ctx);
    };
    o->evaluate = [](const std::string& run_dir, const std::string& sequence_dir) {
      EvaluateRunFolder({run_dir, sequence_dir, "", 5.0, 30.0});
    };
    ctx.exit_code = experiments::RunBench(*o) > 0 ? 1 : 0;
  });
}

}  // namespace pgff::cli
