// `pgff bench` (issue 9): generates a suite's sequences, runs every (sequence, method, run) with the same
// code as `pgff run` and `pgff eval run`, and writes the paper's tables (experiments/tables.h).
//
// OUT/ layout:
//   suite.json                      the suite actually run (sequences, methods, runs); the tables read it
//   sequences/<name>/               simulated sequence (pgff-sim format)
//   sequences/<name>.params.json    its simulation parameters, written after the sequence: the sequence is
//                                   reused when they match, regenerated otherwise
//   configs/<method>.yaml           config overrides of a method (the Table-7 ablations)
//   runs/<sequence>/<method>/run<r>/  results folder of `pgff run` (+ eval.json for loop runs; map.ply
//                                   only with --keep-maps or for the report run) and
//                                   bench_run.json, written last: a folder without it is run again, so
//                                   the suite resumes after Ctrl-C; a failure is recorded there with its
//                                   reason and the suite goes on
//   runs/<sequence>/<method>/run<r>.log  with --jobs N > 1: the child processes' output
//   tables.md, tables/<id>.csv|json, bench.json (wall time, counts)
#pragma once

#include <string>
#include <vector>

#include "commands.h"

namespace pgff::cli {

struct BenchOptions {
  std::string suite;
  std::string out;
  int runs = 0;                        ///< > 0: replaces the suite's count
  std::vector<std::string> methods;    ///< empty: the suite's
  std::vector<std::string> sequences;  ///< names or types; empty: all
  int threads = 1;                     ///< per run and for the ray caster (results do not depend on it)
  /// Runs at a time. 1: one after the other in this process; N > 1: N child processes of this executable
  /// (`pgff run`, `pgff eval run`), each run's output in runs/<sequence>/<method>/run<r>.log. The tables
  /// do not depend on it.
  int jobs = 1;
  double duration_s = 0.0;             ///< > 0: every sequence is this long (smoke tests)
  std::string shared_data;             ///< empty: $PGFF_SHARED_DATA_DIR, else the build's default
  /// Keep map.ply of every run. Without it only the report run keeps its map: the tables do not read
  /// maps, and paper-sim's would take ~5 GB next to its ~27 GB of sequences.
  bool keep_maps = false;
};

/// Runs the suite; sets ctx.exit_code to 1 when some run failed (everything else is still written).
void RunBench(const BenchOptions& options, Context& ctx);

}  // namespace pgff::cli
