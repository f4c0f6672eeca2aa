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

// The ETA assumes the remaining logs take as long as the finished ones did on average, `jobs` at a time
// (a log's frame count is not known before it is opened).
BatchOutcome RunBatchLocally(const BatchPlan& plan, const BatchRunOptions& options) {
  const double t0 = Now();
  WritePlan(plan);
  const std::vector<std::size_t> pending = PendingLogs(plan);
  BatchOutcome outcome;
  outcome.logs = plan.logs.size();
  outcome.skipped = plan.logs.size() - pending.size();
  const auto say = [&](const std::string& line) {
    if (options.on_line) options.on_line(line);
  };
  say(fmt::format("batch: {} logs, {} complete (skipped), {} to run, {} at a time", plan.logs.size(),
                  outcome.skipped, pending.size(), options.jobs));
  std::map<pid_t, std::size_t> children;  // pid -> index into pending
  std::size_t next = 0, finished = 0;
  double busy_s = 0.0;
  std::map<pid_t, double> started;
  while (next < pending.size() || !children.empty()) {
    while (children.size() < static_cast<std::size_t>(std::max(1, options.jobs)) && next < pending.size()) {
      const BatchLog& log = plan.logs[pending[next]];
      ClearLog(plan, log);
      const pid_t pid = experiments::SpawnLogged(plan.pgff, RunArguments(plan, log), ConsoleLog(plan, log));
      children[pid] = next++;
      started[pid] = Now();
    }
    const experiments::ChildExit exit = experiments::WaitForAnyChild();
    const auto it = children.find(exit.pid);
    if (it == children.end()) continue;  // not a log of ours
    const BatchLog& log = plan.logs[pending[it->second]];
    busy_s += Now() - started[exit.pid];
    children.erase(it);
    bool ok = false;
    const std::string result = Outcome(plan, log, exit, &ok);
    ++(ok ? outcome.ran : outcome.failed);
    ++finished;
    const double eta = busy_s / finished * (pending.size() - finished) / std::max(1, options.jobs);
    say(fmt::format("batch [{}/{}] {}: {} | elapsed {}, ETA {}", finished, pending.size(), log.name, result,
                    FormatDuration(Now() - t0), FormatDuration(eta)));
  }
  outcome.wall_time_s = Now() - t0;
  return outcome;
}

}  // namespace pgff::batch
