// BenchRunner: the runs of a suite (bench_runner.cc) and its tables and summaries (bench_summary.cc).
// Private to the module.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bench_folder.h"
#include "pgff/experiments/bench_runner.h"
#include "pgff/experiments/suite.h"

namespace pgff::experiments::bench {

struct Pending {
  RunSpec spec;
  const MethodSpec* method = nullptr;
  const SequenceSpec* sequence = nullptr;
  nlohmann::json identity;
};

class BenchRunner {
 public:
  BenchRunner(const BenchOptions& o, SuiteSpec suite)
      : o_(o), out_(o.out), suite_(std::move(suite)), start_s_(Now()) {}

  /// The whole suite; returns the number of failed runs.
  std::size_t Run();

 private:
  void Execute(const std::vector<RunSpec>& plan);
  bool EnsureSequence(const SequenceSpec& s, std::string* failure);
  void ExecuteRun(const Pending& p, std::size_t index, const std::vector<Pending>& pending);
  void ExecuteInChildren(const std::vector<Pending>& pending);
  RunRequest RequestFor(const Pending& p) const;
  nlohmann::json RunInProcess(const Pending& p, const RunRequest& request) const;
  std::vector<std::string> RunArguments(const Pending& p) const;
  std::string Summarise(const Pending& p, const nlohmann::json& manifest, std::string* failure);
  void FinishRun(const Pending& p, double t0, const std::string& failure, const std::string& result,
                 std::size_t index, const std::vector<Pending>& pending);
  void WriteMarker(const fs::path& run_dir, const nlohmann::json& identity, const std::string& failure,
                   double seconds);
  double EtaSeconds(const std::vector<Pending>& pending, std::size_t next) const;
  void DropFinishedSequence(const std::string& name);
  bool ReviseDeterministicMethods();
  std::string WriteReport();
  std::vector<std::string> TablesHeader(const std::string& report, bool final_write) const;
  void WriteSummary(const std::string& report, bool final_write) const;
  void WriteTablesAndSummary(const std::string& report, bool final_write);

  fs::path SequenceDir(const std::string& name) const { return out_ / "sequences" / name; }
  fs::path RunDir(const RunSpec& r) const { return out_ / "runs" / r.Key(); }

  const BenchOptions& o_;
  fs::path out_;
  SuiteSpec suite_;
  double start_s_;
  std::size_t planned_ = 0, made_ = 0, reused_ = 0, failed_ = 0;
  double run_seconds_ = 0.0, simulate_seconds_ = 0.0;
  std::map<std::string, std::pair<double, std::size_t>>
      speed_;  ///< method -> (seconds, frames) this invocation
  std::map<std::string, std::string> sequence_failures_;
  std::map<std::string, std::size_t> runs_left_;       ///< per sequence: this pass's runs not finished
  nlohmann::json previous_ = nlohmann::json::array();  ///< earlier invocations' entries of bench.json
};

}  // namespace pgff::experiments::bench
