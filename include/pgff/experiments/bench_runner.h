// `pgff bench` (issue 9): generates a suite's sequences, runs every (sequence, method, run) with the same
// code as `pgff run` (RunToFolder) and `pgff eval run`, and writes the paper's tables (experiments/tables.h).
//
// OUT/ layout:
//   suite.json                      the suite actually run (sequences, methods, runs); the tables read it
//   sequences/<name>/               simulated sequence (pgff-sim format)
//   sequences/<name>.params.json    its simulation parameters, written after the sequence: the sequence is
//                                   reused when they match, regenerated otherwise (--drop-sequences
//                                   deletes both once the sequence's runs are done)
//   configs/<method>.yaml           config overrides of a method (the Table-7 ablations)
//   runs/<sequence>/<method>/run<r>/  results folder of `pgff run` (+ eval.json for loop runs; map.ply
//                                   only with --keep-maps or for the report run) and
//                                   bench_run.json, written last: a folder without it is run again, so
//                                   the suite resumes after Ctrl-C; a failure is recorded there with its
//                                   reason and the suite goes on
//   runs/<sequence>/<method>/run<r>.log  with --jobs N > 1: the child processes' output
//   tables.md, tables/<id>.csv|json, bench.json (wall time, counts)
#pragma once

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/app/run_folder.h"

namespace pgff::experiments {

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
  double duration_s = 0.0;  ///< > 0: every sequence is this long (smoke tests)
  std::string shared_data;  ///< empty: $PGFF_SHARED_DATA_DIR, else the build's default
  /// Keep map.ply of every run. Without it only the report run keeps its map: the tables do not read
  /// maps, and they would take GBs next to the sequences.
  bool keep_maps = false;
  /// Delete a sequence once every planned run of it is done (the report sequence excepted: its figures
  /// read it). The disk then holds the sequences in use, not the whole suite's: an HDL-32E sequence is
  /// ~16 MB per second of recording, ~11 GB for a 1 km corridor walk at that rate (docs/EXPERIMENTS.md,
  /// "Disk"). A later invocation that still needs a run regenerates the sequence (the same bytes: it is
  /// simulated from its parameters).
  bool drop_sequences = false;
  bool quiet = false;  ///< no progress lines (the per-run result lines are printed regardless)
  /// With jobs == 1: one run in this process, returning its run.json manifest and throwing on failure.
  /// quiet is set off a terminal (per-frame progress only there). Empty: RunToFolder + ThrowIfStopped.
  std::function<nlohmann::json(const RunRequest& request, bool quiet)> run;
  /// With jobs == 1: `pgff eval run` of a loop run's folder against its sequence (writes eval.json);
  /// required for suites with loop methods. With jobs > 1 the children run `pgff eval run` themselves.
  std::function<void(const std::string& run_dir, const std::string& sequence_dir)> evaluate;
};

/// Runs the suite (everything is written even when some runs fail); returns the number of failed runs.
std::size_t RunBench(const BenchOptions& options);

}  // namespace pgff::experiments
