#include "pgff/batch/batch_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>

#include "pgff/app/progress.h"
#include "pgff/experiments/subprocess.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"

namespace pgff::batch {

namespace fs = std::filesystem;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// What the progress line says of a finished log: its frames and speed from run.json, or its error.
std::string Outcome(const BatchPlan& plan, const BatchLog& log, const experiments::ChildExit& exit,
                    bool* ok) {
  const nlohmann::json run = results::ReadJsonFile(RunDir(plan, log) / results::kRunJson);
  *ok = exit.ok && run.is_object() && run.value("status", std::string()) == "complete";
  if (!*ok) {
    // The console log keeps the exit status, as the Slurm task's does, for the summary's error column.
    std::ofstream(ConsoleLog(plan, log), std::ios::app) << "pgff batch: " << exit.description << "\n";
    return "FAILED: " + experiments::ErrorLine(ConsoleLog(plan, log));
  }
  const std::size_t frames = run["counts"].value("frames", std::size_t{0});
  const double seconds = run.value("wall_time_s", 0.0);
  return fmt::format("ok, {} frames in {:.1f} s ({:.1f} frames/s)", frames, seconds,
                     frames / std::max(seconds, 1e-9));
}

}  // namespace

std::vector<std::size_t> PendingLogs(const BatchPlan& plan) {
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < plan.logs.size(); ++k)
    if (!LogComplete(plan, plan.logs[k])) pending.push_back(k);
  return pending;
}

void ClearLog(const BatchPlan& plan, const BatchLog& log) {
  fs::remove_all(RunDir(plan, log));
  fs::remove(ConsoleLog(plan, log));
}

namespace {

// The children of one local batch: at most `jobs` at a time, and the time they took for the ETA.
class LocalRunner {
 public:
  LocalRunner(const BatchPlan& plan, const BatchRunOptions& options, std::vector<std::size_t> pending)
      : plan_(plan), options_(options), pending_(std::move(pending)), t0_(Now()) {}

  void Run(BatchOutcome& outcome) {
    while (next_ < pending_.size() || !children_.empty()) {
      while (children_.size() < static_cast<std::size_t>(std::max(1, options_.jobs)) &&
             next_ < pending_.size())
        Start(plan_.logs[pending_[next_++]]);
      const experiments::ChildExit exit = experiments::WaitForAnyChild();
      const auto it = children_.find(exit.pid);
      if (it == children_.end()) continue;  // not a log of ours
      Finish(*it->second.first, it->second.second, exit, outcome);
      children_.erase(it);
    }
  }

 private:
  void Start(const BatchLog& log) {
    ClearLog(plan_, log);
    children_[experiments::SpawnLogged(plan_.pgff, RunArguments(plan_, log), ConsoleLog(plan_, log))] = {
        &log, Now()};
  }

  // The ETA assumes the remaining logs take as long as the finished ones did on average, `jobs` at a time
  // (a log's frame count is not known before it is opened).
  void Finish(const BatchLog& log, double started_s, const experiments::ChildExit& exit,
              BatchOutcome& outcome) {
    busy_s_ += Now() - started_s;
    bool ok = false;
    const std::string result = Outcome(plan_, log, exit, &ok);
    ++(ok ? outcome.ran : outcome.failed);
    ++finished_;
    const double eta = busy_s_ / finished_ * (pending_.size() - finished_) / std::max(1, options_.jobs);
    if (options_.on_line) {
      options_.on_line(fmt::format("batch [{}/{}] {}: {} | elapsed {}, ETA {}", finished_, pending_.size(),
                                   log.name, result, FormatDuration(Now() - t0_), FormatDuration(eta)));
    }
  }

  const BatchPlan& plan_;
  const BatchRunOptions& options_;
  const std::vector<std::size_t> pending_;
  const double t0_;
  std::map<pid_t, std::pair<const BatchLog*, double>> children_;  ///< pid -> log, start time
  std::size_t next_ = 0, finished_ = 0;
  double busy_s_ = 0.0;
};

}  // namespace

BatchOutcome RunBatchLocally(const BatchPlan& plan, const BatchRunOptions& options) {
  const double t0 = Now();
  WritePlan(plan);
  std::vector<std::size_t> pending = PendingLogs(plan);
  BatchOutcome outcome;
  outcome.logs = plan.logs.size();
  outcome.skipped = plan.logs.size() - pending.size();
  if (options.on_line) {
    options.on_line(fmt::format("batch: {} logs, {} complete (skipped), {} to run, {} at a time",
                                plan.logs.size(), outcome.skipped, pending.size(), options.jobs));
  }
  LocalRunner(plan, options, std::move(pending)).Run(outcome);
  outcome.wall_time_s = Now() - t0;
  return outcome;
}

}  // namespace pgff::batch
