#include "bench_runner.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "bench_sequences.h"
#include "eval_run.h"
#include "pgff/app/progress.h"
#include "pgff/common/error.h"
#include "pgff/experiments/tables.h"
#include "pgff/features/params.h"
#include "pgff/render/report.h"
#include "run_command.h"
#include "subprocess.h"

#ifndef PGFF_SHARED_DATA_DIR_DEFAULT
#define PGFF_SHARED_DATA_DIR_DEFAULT ""
#endif

namespace pgff::cli {

namespace fs = std::filesystem;
using experiments::MethodSpec;
using experiments::RunSpec;
using experiments::SequenceSpec;
using experiments::SuiteSpec;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void WriteJson(const fs::path& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw RuntimeError(fmt::format("{}: cannot write", path.string()));
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return in ? nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false) : nlohmann::json();
}

fs::path SharedDataDir(const BenchOptions& o) {
  if (!o.shared_data.empty()) return o.shared_data;
  if (const char* env = std::getenv("PGFF_SHARED_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return PGFF_SHARED_DATA_DIR_DEFAULT;
}

SuiteSpec PrepareSuite(const BenchOptions& o) {
  const fs::path shared = SharedDataDir(o);
  SuiteSpec suite =
      experiments::MakeSuite(o.suite, shared.empty() ? fs::path() : shared / "trajectories" / "kitti_gt");
  experiments::SelectInSuite(suite, o.methods, o.sequences, o.runs);
  if (o.duration_s > 0) {
    for (SequenceSpec& s : suite.sequences) s.duration_s = o.duration_s;
    suite.notes.push_back(
        fmt::format("--duration {} s: every sequence shortened (a smoke test, not the suite)", o.duration_s));
  }
  if (suite.methods.empty() || suite.sequences.empty())
    throw InputError("bench: the selection leaves nothing to run");
  return suite;
}

// suite.json: the suite the tables describe. A folder of another suite is refused (its runs would mix).
void WriteSuiteJson(const fs::path& out, const SuiteSpec& suite) {
  const nlohmann::json old = ReadJson(out / "suite.json");
  if (old.is_object() && old.value("name", "") != suite.name) {
    throw InputError(fmt::format("{} holds results of suite '{}', not '{}': use another --out", out.string(),
                                 old.value("name", ""), suite.name));
  }
  fs::create_directories(out);
  WriteJson(out / "suite.json", experiments::ToJson(suite));
}

// The ablations' config overrides (the other methods need none).
fs::path MethodConfig(const fs::path& out, const MethodSpec& m) {
  const std::string field = fmt::format("method '{}': ablation", m.name);
  if (ParseSpellingOrThrow<ConsensusAblation>(m.ablation, field) == ConsensusAblation::kNone) return {};
  const fs::path path = out / "configs" / (m.name + ".yaml");
  fs::create_directories(path.parent_path());
  std::ofstream(path) << fmt::format("# pgff bench: {}\nconsensus:\n  ablation: \"{}\"\n", m.label,
                                     m.ablation);
  return path;
}

// What a run folder must have been made with to be reused.
nlohmann::json RunIdentity(const RunSpec& run, const MethodSpec& m, const nlohmann::json& sequence_params) {
  nlohmann::json method = experiments::ToJson(m);
  method.erase("label");          // a row label
  method.erase("deterministic");  // how many runs are made, not how one is made
  return {{"run", experiments::ToJson(run)}, {"method", method}, {"sequence", sequence_params}};
}

bool RunComplete(const fs::path& run_dir, const nlohmann::json& identity) {
  const nlohmann::json marker = ReadJson(run_dir / experiments::kRunMarker);
  return marker.is_object() && marker.value("status", "") == "ok" && marker["identity"] == identity;
}

// One `pgff bench` per output folder at a time: two would rewrite each other's suite.json and tables (a
// second invocation on a folder in use read the first's suite.json and failed on its missing runs).
// flock on OUT/bench.lock, released when the process ends, so a killed bench leaves no stale lock; not
// inherited by the --jobs children (O_CLOEXEC).
class FolderLock {
 public:
  explicit FolderLock(const fs::path& out) {
    fs::create_directories(out);
    const fs::path path = out / "bench.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw RuntimeError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(fmt::format("{} is in use by another pgff bench (it holds {}): wait for it to end or "
                                   "use another --out",
                                   out.string(), path.string()));
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

struct Pending {
  RunSpec spec;
  const MethodSpec* method = nullptr;
  const SequenceSpec* sequence = nullptr;
  nlohmann::json identity;
};

class BenchRunner {
 public:
  BenchRunner(const BenchOptions& o, Context& ctx, SuiteSpec suite)
      : o_(o), ctx_(ctx), out_(o.out), suite_(std::move(suite)), start_s_(Now()) {}

  void Run();

 private:
  void Execute(const std::vector<RunSpec>& plan);
  bool EnsureSequence(const SequenceSpec& s, std::string* failure);
  void ExecuteRun(const Pending& p, std::size_t index, const std::vector<Pending>& pending);
  void ExecuteInChildren(const std::vector<Pending>& pending);
  RunOptions RunOptionsFor(const Pending& p) const;
  std::vector<std::string> RunArguments(const Pending& p) const;
  std::string Summarise(const Pending& p, const nlohmann::json& manifest, std::string* failure);
  void FinishRun(const Pending& p, double t0, const std::string& failure, const std::string& result,
                 std::size_t index, const std::vector<Pending>& pending);
  void WriteMarker(const fs::path& run_dir, const nlohmann::json& identity, const std::string& failure,
                   double seconds);
  double EtaSeconds(const std::vector<Pending>& pending, std::size_t next) const;
  bool ReviseDeterministicMethods();
  std::string WriteReport();
  std::vector<std::string> TablesHeader(const std::string& report, bool final_write) const;
  void WriteSummary(const std::string& report, bool final_write) const;
  void WriteTablesAndSummary(const std::string& report, bool final_write);

  fs::path SequenceDir(const std::string& name) const { return out_ / "sequences" / name; }
  fs::path RunDir(const RunSpec& r) const { return out_ / "runs" / r.Key(); }

  const BenchOptions& o_;
  Context& ctx_;
  fs::path out_;
  SuiteSpec suite_;
  double start_s_;
  std::size_t planned_ = 0, made_ = 0, reused_ = 0, failed_ = 0;
  double run_seconds_ = 0.0, simulate_seconds_ = 0.0;
  std::map<std::string, std::pair<double, std::size_t>>
      speed_;  ///< method -> (seconds, frames) this invocation
  std::map<std::string, std::string> sequence_failures_;
  nlohmann::json previous_ = nlohmann::json::array();  ///< earlier invocations' entries of bench.json
};

bool BenchRunner::EnsureSequence(const SequenceSpec& s, std::string* failure) {
  if (const auto it = sequence_failures_.find(s.name); it != sequence_failures_.end()) {
    *failure = it->second;
    return false;
  }
  const nlohmann::json params = SequenceParams(s);
  if (SequenceReady(SequenceDir(s.name), params)) return true;
  const double t0 = Now();
  try {
    if (!ctx_.quiet) fmt::print("bench: generating sequence {}\n", s.name);
    std::fflush(stdout);
    GenerateSequence(s, SequenceDir(s.name), params, o_.threads, ctx_.quiet);
    simulate_seconds_ += Now() - t0;
    return true;
  } catch (const std::exception& e) {
    *failure = fmt::format("sequence not generated: {}", e.what());
    sequence_failures_[s.name] = *failure;
    fmt::print(stderr, "bench: {}: {}\n", s.name, *failure);
    return false;
  }
}

void BenchRunner::WriteMarker(const fs::path& run_dir, const nlohmann::json& identity,
                              const std::string& failure, double seconds) {
  fs::create_directories(run_dir);
  nlohmann::json marker = {
      {"identity", identity}, {"status", failure.empty() ? "ok" : "failed"}, {"wall_time_s", seconds}};
  if (!failure.empty()) marker["failure"] = failure;
  WriteJson(run_dir / experiments::kRunMarker, marker);
}

double BenchRunner::EtaSeconds(const std::vector<Pending>& pending, std::size_t next) const {
  double total_s = 0.0;
  std::size_t total_frames = 0;
  for (const auto& [method, sf] : speed_) {
    total_s += sf.first;
    total_frames += sf.second;
  }
  if (total_frames == 0) return -1.0;  // unknown before the first run
  double eta = 0.0;
  for (std::size_t k = next; k < pending.size(); ++k) {
    const auto it = speed_.find(pending[k].method->name);
    const double s_per_frame = it != speed_.end() && it->second.second > 0
                                   ? it->second.first / it->second.second
                                   : total_s / total_frames;
    eta += s_per_frame *
           static_cast<double>(SequenceFrames(SequenceDir(pending[k].sequence->name), *pending[k].sequence));
  }
  return eta;
}

// One run's `pgff run` options: ExecuteRun passes them in-process, RunArguments turns them into a child's
// command line.
RunOptions BenchRunner::RunOptionsFor(const Pending& p) const {
  RunOptions run;
  run.input = SequenceDir(p.sequence->name).string();
  run.method = p.method->method;
  run.loop = p.method->loop;
  run.config_file = MethodConfig(out_, *p.method).string();
  run.seed = p.spec.seed;
  run.threads = o_.threads;
  run.out = RunDir(p.spec).string();
  return run;
}

std::vector<std::string> BenchRunner::RunArguments(const Pending& p) const {
  const RunOptions run = RunOptionsFor(p);
  std::vector<std::string> args = {"--quiet",       "run",    run.input, "--method", run.method, "--loop",
                                   run.loop,        "--seed", std::to_string(run.seed), "--threads",
                                   std::to_string(run.threads), "--out", run.out};
  if (!run.config_file.empty()) {
    args.push_back("--config");
    args.push_back(run.config_file);
  }
  return args;
}

// The progress line's result from a finished run's run.json; counts its time and frames. Sets *failure
// when the run has no ATE. Drops the run's map.ply unless it is kept.
std::string BenchRunner::Summarise(const Pending& p, const nlohmann::json& manifest, std::string* failure) {
  const fs::path run_dir = RunDir(p.spec);
  const bool report_run = p.spec.sequence == suite_.report_sequence &&
                          p.spec.method == suite_.reference_method && p.spec.run == 0;
  if (!o_.keep_maps && !report_run) fs::remove(run_dir / "map.ply");
  const std::size_t frames = manifest["counts"]["frames"].get<std::size_t>();
  const double seconds = manifest["wall_time_s"].get<double>();
  speed_[p.method->name].first += seconds;
  speed_[p.method->name].second += frames;
  run_seconds_ += seconds;
  const nlohmann::json& m =
      manifest.contains("metrics_odometry") ? manifest["metrics_odometry"] : nlohmann::json();
  if (!m.contains("ate_se3_m")) *failure = m.value("failure", std::string("no ATE in run.json"));
  return fmt::format("{} frames in {:.1f} s ({:.1f} frames/s), ATE {}", frames, seconds,
                     frames / std::max(seconds, 1e-9),
                     m.contains("ate_se3_m") ? fmt::format("{:.3f} m", m["ate_se3_m"]["rmse"].get<double>())
                                             : "-");
}

void BenchRunner::FinishRun(const Pending& p, double t0, const std::string& failure, const std::string& result,
                            std::size_t index, const std::vector<Pending>& pending) {
  WriteMarker(RunDir(p.spec), p.identity, failure, Now() - t0);
  if (failure.empty()) {
    ++made_;
  } else {
    ++failed_;
  }
  // With --jobs N the remaining runs share N processes; the estimate divides by N.
  double eta = EtaSeconds(pending, index + 1);
  if (eta > 0) eta /= std::max(1, o_.jobs);
  fmt::print("bench [{}/{}] {}: {} | elapsed {}, ETA {}\n", index + 1, pending.size(), p.spec.Key(),
             failure.empty() ? "ok, " + result : "FAILED: " + failure, FormatDuration(Now() - start_s_),
             eta < 0 ? std::string("?") : FormatDuration(eta));
  std::fflush(stdout);
  WriteTablesAndSummary("", false);  // after every run: nothing computed is lost on Ctrl-C
}

void BenchRunner::ExecuteRun(const Pending& p, std::size_t index, const std::vector<Pending>& pending) {
  const fs::path run_dir = RunDir(p.spec);
  const double t0 = Now();
  std::string failure, result;
  if (EnsureSequence(*p.sequence, &failure)) {
    try {
      fs::remove_all(run_dir);
      const RunOptions run = RunOptionsFor(p);
      Context run_ctx = ctx_;
      run_ctx.quiet = ctx_.quiet || isatty(fileno(stderr)) == 0;  // per-frame progress only on a terminal
      const nlohmann::json manifest = RunCommand(run, run_ctx);
      if (p.method->purpose == "loops") EvaluateRunFolder({run_dir.string(), run.input, "", 5.0, 30.0});
      result = Summarise(p, manifest, &failure);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  FinishRun(p, t0, failure, result, index, pending);
}

// --jobs N > 1: up to N runs at a time, each `pgff run` (then `pgff eval run` for loop runs) in a child
// process of this executable with the same arguments as ExecuteRun, its output in runs/.../run<r>.log.
// Sequences are generated here, one at a time, before their first run starts. The tables read only the
// run folders, so they do not depend on N.
void BenchRunner::ExecuteInChildren(const std::vector<Pending>& pending) {
  const fs::path self = SelfExecutable();
  struct Child {
    std::size_t k;
    double t0;
    bool evaluating;
  };
  std::map<pid_t, Child> children;
  std::size_t next = 0, finished = 0;
  const auto log_of = [&](const Pending& p) {
    const fs::path run_dir = RunDir(p.spec);
    return run_dir.parent_path() / (run_dir.filename().string() + ".log");
  };
  const auto start = [&](std::size_t k) {
    const Pending& p = pending[k];
    const double t0 = Now();
    std::string failure;
    if (EnsureSequence(*p.sequence, &failure)) {
      try {
        fs::remove_all(RunDir(p.spec));
        fs::create_directories(RunDir(p.spec).parent_path());
        fs::remove(log_of(p));
        children[SpawnLogged(self, RunArguments(p), log_of(p))] = {k, t0, false};
        return;
      } catch (const std::exception& e) {
        failure = e.what();
      }
    }
    FinishRun(p, t0, failure, "", finished++, pending);
  };
  while (next < pending.size() || !children.empty()) {
    while (children.size() < static_cast<std::size_t>(o_.jobs) && next < pending.size()) start(next++);
    if (children.empty()) continue;
    const ChildExit exit = WaitForAnyChild();
    const auto it = children.find(exit.pid);
    if (it == children.end()) continue;  // not a run of ours
    const Child child = it->second;
    children.erase(it);
    const Pending& p = pending[child.k];
    std::string failure, result;
    if (!exit.ok) {
      failure = fmt::format("{} ({}; log {})", ErrorLine(log_of(p)), exit.description, log_of(p).string());
    } else if (!child.evaluating && p.method->purpose == "loops") {
      try {
        const std::vector<std::string> args = {"--quiet", "eval", "run", RunDir(p.spec).string(), "--gt",
                                               SequenceDir(p.sequence->name).string()};
        children[SpawnLogged(self, args, log_of(p))] = {child.k, child.t0, true};
        continue;
      } catch (const std::exception& e) {
        failure = e.what();
      }
    } else {
      try {
        result = Summarise(p, ReadJson(RunDir(p.spec) / "run.json"), &failure);
      } catch (const std::exception& e) {
        failure = fmt::format("{}: unreadable run.json: {}", RunDir(p.spec).string(), e.what());
      }
    }
    FinishRun(p, child.t0, failure, result, finished++, pending);
  }
}

void BenchRunner::Execute(const std::vector<RunSpec>& plan) {
  std::vector<Pending> pending;
  std::size_t reused = 0;
  for (const RunSpec& spec : plan) {
    Pending p{spec,
              experiments::FindMethod(suite_, spec.method),
              experiments::FindSequence(suite_, spec.sequence),
              {}};
    p.identity = RunIdentity(spec, *p.method, SequenceParams(*p.sequence));
    if (RunComplete(RunDir(spec), p.identity)) {
      ++reused;
    } else {
      pending.push_back(p);
    }
  }
  if (planned_ == 0) reused_ = reused;  // a second pass (revised methods) finds this pass's runs complete
  planned_ = std::max(planned_, plan.size());
  fmt::print(
      "bench: suite {}: {} sequences, {} methods, {} runs each -> {} runs planned, {} complete (reused), {} "
      "to run\n",
      suite_.name, suite_.sequences.size(), suite_.methods.size(), suite_.runs, plan.size(), reused,
      pending.size());
  std::fflush(stdout);
  if (o_.jobs > 1) {
    ExecuteInChildren(pending);
  } else {
    for (std::size_t k = 0; k < pending.size(); ++k) ExecuteRun(pending[k], k, pending);
  }
}

// A method expected to draw no random numbers whose repeat differed is run N times like the others.
bool BenchRunner::ReviseDeterministicMethods() {
  const experiments::BenchData data = experiments::LoadBench(out_);
  bool revised = false;
  for (MethodSpec& m : suite_.methods) {
    const auto it = data.repeats.find(m.name);
    if (!m.deterministic || it == data.repeats.end() ||
        it->second.result != experiments::RepeatCheck::Result::kDifferent)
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
  if (revised) WriteJson(out_ / "suite.json", experiments::ToJson(suite_));
  return revised;
}

std::string BenchRunner::WriteReport() {
  const experiments::BenchData data = experiments::LoadBench(out_);
  std::vector<std::string> candidates;
  for (const RunSpec& r : experiments::PlanRuns(suite_)) {
    if (r.run != 0 || data.records.at(r.Key()).status != experiments::RunRecord::Status::kOk) continue;
    const bool preferred = r.sequence == suite_.report_sequence && r.method == suite_.reference_method;
    candidates.insert(preferred ? candidates.begin() : candidates.end(), r.Key());
  }
  if (candidates.empty()) return {};
  const fs::path run_dir = out_ / "runs" / candidates.front();
  if (!fs::is_regular_file(run_dir / "report" / "report.html")) {
    render::ReportOptions options;
    options.quiet = true;
    try {
      render::WriteReport(run_dir, options);
    } catch (const std::exception& e) {
      fmt::print(stderr, "bench: figure report of {} failed: {}\n", candidates.front(), e.what());
      return {};
    }
  }
  return (fs::path("runs") / candidates.front() / "report" / "report.html").string();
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
  const experiments::BenchData data = experiments::LoadBench(out_);
  experiments::WriteTables(out_, experiments::BuildTables(data), TablesHeader(report, final_write));
  WriteSummary(report, final_write);
}

void BenchRunner::Run() {
  WriteSuiteJson(out_, suite_);
  const nlohmann::json old = ReadJson(out_ / "bench.json");
  if (old.is_object() && old.contains("invocations") && old["invocations"].is_array())
    previous_ = old["invocations"];
  for (const std::string& n : suite_.notes) fmt::print("bench: note: {}\n", n);
  Execute(experiments::PlanRuns(suite_));
  if (ReviseDeterministicMethods()) Execute(experiments::PlanRuns(suite_));
  const std::string report = WriteReport();
  WriteTablesAndSummary(report, true);
  fmt::print("bench: {} runs planned: {} made, {} reused, {} failed; total wall time {}\n", planned_, made_,
             reused_, failed_, FormatDuration(Now() - start_s_));
  fmt::print("bench: tables in {}, CSV/JSON in {}{}\n", (out_ / "tables.md").string(),
             (out_ / "tables").string(),
             report.empty() ? std::string() : fmt::format(", figure report {}", (out_ / report).string()));
  ctx_.exit_code = failed_ > 0 ? 1 : 0;
  if (failed_ > 0) fmt::print(stderr, "bench: {} runs failed; their reasons are in tables.md\n", failed_);
}

}  // namespace

void RunBench(const BenchOptions& options, Context& ctx) {
  SuiteSpec suite = PrepareSuite(options);  // bad names fail before the folder is touched
  const FolderLock lock(options.out);
  BenchRunner(options, ctx, std::move(suite)).Run();
}

}  // namespace pgff::cli
