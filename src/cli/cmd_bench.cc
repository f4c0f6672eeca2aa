// `pgff bench --suite paper-sim|quick --out DIR [--runs N] [--methods LIST] [--sequences LIST] [--threads
// N]`: the experiment suite of the paper's tables on simulated sequences (issue 9; suites in
// include/pgff/experiments/suite.h, the folder layout in bench_runner.h, the tables in
// include/pgff/experiments/tables.h). Resumable: run the same command again after an interruption.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "bench_runner.h"
#include "commands.h"
#include "pgff/experiments/suite.h"

namespace pgff::cli {

void AddBenchCommand(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<BenchOptions>();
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
  sub->callback([o, &ctx] { RunBench(*o, ctx); });
}

}  // namespace pgff::cli
