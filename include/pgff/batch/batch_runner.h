// Runs a batch on this machine: each log's `pgff run` (RunArguments) in a child process of the pgff
// executable, up to `jobs` at a time, through the bench's child-process runner (experiments/subprocess.h).
// A child per log also for jobs = 1: a log that crashes its process cannot stop the others.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "pgff/batch/batch_plan.h"

namespace pgff::batch {

struct BatchRunOptions {
  int jobs = 1;
  /// Receives each progress line ("batch [3/6] name: ok, ... | elapsed 12 s, ETA 24 s"); none when empty.
  std::function<void(const std::string&)> on_line;
};

struct BatchOutcome {
  std::size_t logs = 0;
  std::size_t skipped = 0;  ///< complete with the same command line: not run again
  std::size_t ran = 0;      ///< run now and complete
  std::size_t failed = 0;   ///< run now and failed or stopped
  double wall_time_s = 0.0;
};

/// The logs a resumed batch runs: those that are not LogComplete. Their indices in plan.logs.
std::vector<std::size_t> PendingLogs(const BatchPlan& plan);

/// Removes a pending log's old folder and console log before it is redone.
void ClearLog(const BatchPlan& plan, const BatchLog& log);

/// Writes the plan, runs every pending log and returns the counts. The summary is written by the caller
/// (SummarizeBatch), so that the local and the Slurm path write it the same way.
BatchOutcome RunBatchLocally(const BatchPlan& plan, const BatchRunOptions& options);

}  // namespace pgff::batch
