// The suite's second pass, figure report, tables and bench.json; RunBench.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "bench_runner_internal.h"
#include "pgff/app/progress.h"
#include "pgff/common/error.h"
#include "pgff/experiments/tables.h"
#include "pgff/results/layout.h"
#include "pgff/render/report.h"

namespace pgff::experiments {

namespace bench {

// A method expected to draw no random numbers whose repeat differed is run N times like the others.
bool BenchRunner::ReviseDeterministicMethods() {
  const BenchData data = LoadBench(out_);
  bool revised = false;
  for (MethodSpec& m : suite_.methods) {
    const auto it = data.repeats.find(m.name);
    if (!m.deterministic || it == data.repeats.end() || it->second.result != RepeatCheck::Result::kDifferent)
      continue;
    fmt::print(stderr,
               "bench: warning: {} was expected to be deterministic but its repeat on {} differed; running "
               "all {} runs\n",
               m.name, it->second.sequence, suite_.runs);
    suite_.notes.push_back(
        fmt::format("{}: its repeat on {} differed from run0, so it was run {} times like the "
                    "randomised methods",
                    m.name, it->second.sequence, suite_.runs));
    m.deterministic = false;
    revised = true;
  }
  if (revised) WriteJson(out_ / "suite.json", ToJson(suite_));
  return revised;
}

std::string BenchRunner::WriteReport() {
  const BenchData data = LoadBench(out_);
  std::vector<std::string> candidates;
  for (const RunSpec& r : PlanRuns(suite_)) {
    if (r.run != 0 || data.records.at(r.Key()).status != RunRecord::Status::kOk) continue;
    const bool preferred = r.sequence == suite_.report_sequence && r.method == suite_.reference_method;
    candidates.insert(preferred ? candidates.begin() : candidates.end(), r.Key());
  }
  if (candidates.empty()) return {};
  const fs::path run_dir = out_ / "runs" / candidates.front();
  if (!fs::is_regular_file(run_dir / results::kReportDir / results::kReportHtml)) {
    render::ReportOptions options;
    options.quiet = true;
    try {
      render::WriteReport(run_dir, options);
    } catch (const std::exception& e) {
      fmt::print(stderr, "bench: figure report of {} failed: {}\n", candidates.front(), e.what());
      return {};
    }
  }
  return (fs::path("runs") / candidates.front() / results::kReportDir / results::kReportHtml).string();
}

std::vector<std::string> BenchRunner::TablesHeader(const std::string& report, bool final_write) const {
  std::vector<std::string> header = {fmt::format("# pgff bench: suite {}", suite_.name), ""};
  header.push_back(fmt::format("{} runs per method (run r uses run.seed r + 1); {} sequences:", suite_.runs,
                               suite_.sequences.size()));
  for (const SequenceSpec& s : suite_.sequences) {
    header.push_back(fmt::format(
        "- {}: world {}, trajectory {}{}{}, seed {}, {}, {} + {} IMU", s.name, s.world, s.trajectory,
        s.trajectory_first_pose > 0 ? fmt::format(" from pose {}", s.trajectory_first_pose) : "",
        s.vehicle_scale ? " (vehicle scale)" : "", s.seed,
        s.duration_s > 0 ? fmt::format("{:.0f} s", s.duration_s) : "whole route", s.sensor, s.imu));
  }
  std::vector<std::string> methods;
  for (const MethodSpec& m : suite_.methods) methods.push_back(fmt::format("{} ({})", m.name, m.label));
  header.push_back("");
  header.push_back(fmt::format("Methods: {}.", fmt::join(methods, "; ")));
  for (const std::string& n : suite_.notes) header.push_back("Note: " + n);
  if (!report.empty()) header.push_back(fmt::format("\nFigure report of one run: [{}]({})", report, report));
  double total = Now() - start_s_;
  for (const nlohmann::json& p : previous_) total += p.value("wall_time_s", 0.0);
  header.push_back(
      fmt::format("\nTiming: this invocation {} ({}): {} runs made, {} reused, {} failed; the runs' own time "
                  "{}, sequence "
                  "generation {}. All {} invocations on this folder: {}.",
                  FormatDuration(Now() - start_s_), final_write ? "complete" : "in progress", made_, reused_,
                  failed_, FormatDuration(run_seconds_), FormatDuration(simulate_seconds_),
                  previous_.size() + 1, FormatDuration(total)));
  return header;
}

// bench.json: this invocation's counts and times, and every earlier invocation's (a resumed suite's
// wall time is their sum).
void BenchRunner::WriteSummary(const std::string& report, bool final_write) const {
  nlohmann::json now = {{"complete", final_write},    {"wall_time_s", Now() - start_s_},
                        {"runs_planned", planned_},   {"runs_made", made_},
                        {"runs_reused", reused_},     {"runs_failed", failed_},
                        {"run_time_s", run_seconds_}, {"simulate_time_s", simulate_seconds_}};
  for (const auto& [method, sf] : speed_)
    now["seconds_per_frame"][method] = sf.second > 0 ? sf.first / sf.second : 0.0;
  nlohmann::json summary = now;
  summary["suite"] = suite_.name;
  summary["tables"] = "tables.md";
  summary["report"] = report;
  summary["invocations"] = previous_;
  summary["invocations"].push_back(now);
  double total = 0.0;
  for (const nlohmann::json& p : summary["invocations"]) total += p.value("wall_time_s", 0.0);
  summary["wall_time_s_all_invocations"] = total;
  WriteJson(out_ / "bench.json", summary);
}

void BenchRunner::WriteTablesAndSummary(const std::string& report, bool final_write) {
  const BenchData data = LoadBench(out_);
  WriteTables(out_, BuildTables(data), TablesHeader(report, final_write));
  WriteSummary(report, final_write);
}

std::size_t BenchRunner::Run() {
  WriteSuiteJson(out_, suite_);
  const nlohmann::json old = ReadJson(out_ / "bench.json");
  if (old.is_object() && old.contains("invocations") && old["invocations"].is_array())
    previous_ = old["invocations"];
  for (const std::string& n : suite_.notes) fmt::print("bench: note: {}\n", n);
  Execute(PlanRuns(suite_));
  if (ReviseDeterministicMethods()) Execute(PlanRuns(suite_));
  const std::string report = WriteReport();
  WriteTablesAndSummary(report, true);
  fmt::print("bench: {} runs planned: {} made, {} reused, {} failed; total wall time {}\n", planned_, made_,
             reused_, failed_, FormatDuration(Now() - start_s_));
  fmt::print("bench: tables in {}, CSV/JSON in {}{}\n", (out_ / "tables.md").string(),
             (out_ / "tables").string(),
             report.empty() ? std::string() : fmt::format(", figure report {}", (out_ / report).string()));
  if (failed_ > 0) fmt::print(stderr, "bench: {} runs failed; their reasons are in tables.md\n", failed_);
  return failed_;
}

}  // namespace bench

std::size_t RunBench(const BenchOptions& options) {
  SuiteSpec suite = bench::PrepareSuite(options);  // bad names fail before the folder is touched
  const bench::FolderLock lock(options.out);
  return bench::BenchRunner(options, std::move(suite)).Run();
}

}  // namespace pgff::experiments
