// `pgff batch --slurm`: the batch as a Slurm job array on an existing cluster (issue 24). One array task per
// pending log runs exactly the local path's command line (RunArguments) with its console in DIR/<name>.log;
// a summary job that depends on the array (afterany: it runs also when tasks fail) writes batch.json and
// batch.html with `pgff batch --summarize DIR`. Both scripts go to DIR/slurm/ and are submitted with
// sbatch, which reads the cluster's configuration as usual ($SLURM_CONF or /etc/slurm/slurm.conf).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/batch/batch_plan.h"

namespace pgff::batch {

struct SlurmOptions {
  std::string partition;  ///< #SBATCH --partition; empty: the cluster's default
  std::string time;       ///< --time per task ("01:00:00"); empty: the partition's default
  std::string mem;        ///< --mem per task ("8G"); empty: the cluster's default
  int cpus = 0;           ///< --cpus-per-task; 0: not set. Not turned into --threads: the task's command line
                          ///< stays the local path's (pass --threads with the run options to match it)
  bool dry_run = false;   ///< write the scripts, do not submit
};

struct SlurmSubmission {
  std::filesystem::path array_script;    ///< DIR/slurm/batch_array.sh (absent when no log is pending)
  std::filesystem::path summary_script;  ///< DIR/slurm/batch_summary.sh
  std::vector<std::size_t> tasks;        ///< the array indices = indices of the pending logs in the plan
  std::string array_job_id;              ///< empty for a dry run or when nothing is pending
  std::string summary_job_id;            ///< empty for a dry run
};

/// The array script for the given logs (indices into plan.logs): the #SBATCH header and one case per
/// task with its command line quoted for bash.
std::string ArrayScript(const BatchPlan& plan, const std::vector<std::size_t>& tasks, const SlurmOptions& o);
/// The summary job's script: `pgff --quiet batch --summarize DIR`.
std::string SummaryScript(const BatchPlan& plan, const SlurmOptions& o);

/// Writes the plan and both scripts and submits them unless o.dry_run. A task removes its log's old folder
/// before it runs (a resumed batch's array holds only the pending logs).
/// RuntimeError with sbatch's own message when sbatch is not found or refuses a script.
SlurmSubmission SubmitToSlurm(const BatchPlan& plan, const SlurmOptions& o);

/// A word quoted for bash (single quotes; a quote inside becomes '\'').
std::string ShellQuoted(const std::string& word);

}  // namespace pgff::batch
