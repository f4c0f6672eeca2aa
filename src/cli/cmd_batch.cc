// `pgff batch LOG... | --list FILE --out DIR [--jobs N] [run options] [--slurm ...]` (issue 24): one results
// folder per log, resumable, locally through child processes or as a Slurm job array, then batch.json and
// batch.html. The batch module decides everything; this file parses and prints.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "commands.h"
#include "pgff/batch/batch_plan.h"
#include "pgff/batch/batch_runner.h"
#include "pgff/batch/batch_merge.h"
#include "pgff/batch/batch_summary.h"
#include "pgff/batch/slurm.h"
#include "pgff/common/error.h"
#include "pgff/experiments/subprocess.h"

namespace pgff::cli {

namespace {

namespace fs = std::filesystem;

struct BatchArgs {
  std::vector<std::string> logs;
  std::string list, out, summarize;
  int jobs = 1;
  bool slurm = false, no_thumbnails = false, merge = false;
  batch::SlurmOptions slurm_options;
  std::map<std::string, std::string> run_options;  ///< flag -> value, as given
};

batch::BatchPlan MakePlan(const BatchArgs& a) {
  if (a.out.empty()) throw InputError("pgff batch: --out DIR is required");
  if (a.logs.empty() == a.list.empty())
    throw InputError("pgff batch: give logs as arguments or --list FILE (one of them)");
  batch::BatchPlan plan;
  plan.out = fs::absolute(a.out).lexically_normal();
  plan.pgff = experiments::SelfExecutable();
  plan.logs = a.list.empty() ? batch::LogsFromArguments(a.logs) : batch::ReadListFile(a.list);
  batch::AssignFolderNames(plan.logs);
  std::vector<std::string> tokens;
  for (const std::string& flag : batch::RunOptionFlags()) {  // a fixed order: the same command line each time
    const auto it = a.run_options.find(flag);
    if (it == a.run_options.end() || it->second.empty()) continue;
    tokens.push_back(flag);
    tokens.push_back(it->second);
  }
  plan.run_options = batch::CheckRunOptions(tokens, "pgff batch", fs::current_path());
  return plan;
}

void PrintSummary(const nlohmann::json& summary, const fs::path& dir) {
  std::string counts;
  for (const auto& [status, n] : summary["counts"].items())
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n.get<int>(), status);
  fmt::print("pgff batch: {} logs: {}; summary in {}\n", summary["logs"].size(), counts,
             (dir / batch::kBatchHtml).string());
  for (const nlohmann::json& row : summary["logs"]) {
    if (row["status"] != "complete")
      fmt::print("pgff batch: {} {}: {}\n", row["name"].get<std::string>(), row["status"].get<std::string>(),
                 row["error"].is_string() ? row["error"].get<std::string>() : "");
  }
}

void PrintMerge(const batch::BatchMergeOutcome& m) {
  int accepted = 0;
  for (const merge::InterSessionLoop& l : m.result.loops) accepted += l.accepted;
  fmt::print("pgff batch: merged {} folders into {} ({} inter-session loops, {} component(s)){}{}\n",
             m.merged.size(), m.out.string(), accepted, m.result.components.size(),
             m.left_out.empty() ? "" : "; left out: ", fmt::join(m.left_out, ", "));
}

void RunBatchCommand(const BatchArgs& a, Context& ctx) {
  batch::SummaryOptions summary_options;
  summary_options.thumbnails = !a.no_thumbnails;
  if (!a.summarize.empty()) {
    PrintSummary(batch::SummarizeBatch(a.summarize, summary_options), a.summarize);
    return;
  }
  const batch::BatchPlan plan = MakePlan(a);
  if (a.slurm) {
    const batch::SlurmSubmission s = batch::SubmitToSlurm(plan, a.slurm_options);
    fmt::print("pgff batch: {} of {} logs to run; scripts {} and {}\n", s.tasks.size(), plan.logs.size(),
               s.array_script.empty() ? "(none: all complete)" : s.array_script.string(),
               s.summary_script.string());
    if (!a.slurm_options.dry_run)
      fmt::print("pgff batch: submitted array job {} and summary job {}\n",
                 s.array_job_id.empty() ? "-" : s.array_job_id, s.summary_job_id);
    return;
  }
  batch::BatchRunOptions options;
  options.jobs = a.jobs;
  options.on_line = [&ctx](const std::string& line) {
    if (ctx.quiet) return;
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  const batch::BatchOutcome outcome = batch::RunBatchLocally(plan, options);
  const nlohmann::json summary = batch::SummarizeBatch(plan.out, summary_options);
  PrintSummary(summary, plan.out);
  fmt::print("pgff batch: {} run, {} skipped (complete), {} failed in {:.1f} s\n", outcome.ran,
             outcome.skipped, outcome.failed, outcome.wall_time_s);
  if (a.merge) PrintMerge(batch::MergeBatch(plan.out, summary));
  ctx.exit_code = outcome.failed > 0 ? 1 : 0;
}

}  // namespace

void AddBatchCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* sub =
      app.add_subcommand("batch", "map many logs: one results folder each, batch.json and batch.html");
  sub->add_option("logs", a->logs, "logs (files or folders) to map");
  sub->add_option("--list", a->list, "file with one log per line, optionally followed by its own run options")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", a->out, "batch folder");
  sub->add_option("--jobs", a->jobs, "logs mapped at a time (each in its own process)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--no-thumbnails", a->no_thumbnails, "no trajectory thumbnails in batch.html");
  sub->add_option("--summarize", a->summarize, "only write batch.json and batch.html of this batch folder");
  sub->add_flag("--merge", a->merge, "then merge the complete folders into one multi-session map, OUT/merged");
  sub->add_flag("--slurm", a->slurm, "submit as a Slurm job array (one task per log) and a summary job");
  sub->add_option("--partition", a->slurm_options.partition, "Slurm partition");
  sub->add_option("--time", a->slurm_options.time, "Slurm time limit per log, e.g. 01:00:00");
  sub->add_option("--mem", a->slurm_options.mem, "Slurm memory per log, e.g. 8G");
  sub->add_option("--cpus", a->slurm_options.cpus, "Slurm CPUs per log");
  sub->add_flag("--dry-run", a->slurm_options.dry_run, "with --slurm: write the scripts, do not submit");
  for (const std::string& flag : batch::RunOptionFlags())
    sub->add_option(flag, a->run_options[flag], "passed on to `pgff run` (see pgff run --help)");
  sub->callback([a, &ctx] { RunBatchCommand(*a, ctx); });
}

}  // namespace pgff::cli
