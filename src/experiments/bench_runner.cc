#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "bench_runner_internal.h"
#include "pgff/app/progress.h"
#include "pgff/common/error.h"
#include "pgff/experiments/bench_sequences.h"
#include "pgff/experiments/run_record.h"
#include "pgff/experiments/subprocess.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"

namespace pgff::experiments::bench {

bool BenchRunner::EnsureSequence(const SequenceSpec& s, std::string* failure) {
  if (const auto it = sequence_failures_.find(s.name); it != sequence_failures_.end()) {
    *failure = it->second;
    return false;
  }
  const nlohmann::json params = SequenceParams(s);
  if (SequenceReady(SequenceDir(s.name), params)) return true;
  const double t0 = Now();
  try {
    if (!o_.quiet) fmt::print("bench: generating sequence {}\n", s.name);
    std::fflush(stdout);
    GenerateSequence(s, SequenceDir(s.name), params, o_.threads, o_.quiet);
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
  WriteJson(run_dir / kRunMarker, marker);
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

// One run's `pgff run` request: ExecuteRun runs it in-process, RunArguments turns it into a child's command
// line.
RunRequest BenchRunner::RequestFor(const Pending& p) const {
  RunRequest run;
  run.input = SequenceDir(p.sequence->name).string();
  run.method = p.method->method;
  run.loop = p.method->loop;
  run.config_file = MethodConfig(out_, *p.method).string();
  run.seed = p.spec.seed;
  run.threads = o_.threads;
  run.out = RunDir(p.spec).string();
  return run;
}

// The run and, for a loop run, its evaluation (eval.json), through the caller's functions.
nlohmann::json BenchRunner::RunInProcess(const Pending& p, const RunRequest& request) const {
  const bool quiet = o_.quiet || isatty(fileno(stderr)) == 0;  // per-frame progress only on a terminal
  nlohmann::json manifest;
  if (o_.run) {
    manifest = o_.run(request, quiet);
  } else {
    const pipeline::RunSummary summary = RunToFolder(request);
    ThrowIfStopped(summary);
    manifest = summary.manifest;
  }
  if (p.method->purpose == "loops") {
    if (!o_.evaluate) throw RuntimeError("bench: loop runs need BenchOptions::evaluate (`pgff eval run`)");
    o_.evaluate(request.out, request.input);
  }
  return manifest;
}

std::vector<std::string> BenchRunner::RunArguments(const Pending& p) const {
  const RunRequest run = RequestFor(p);
  std::vector<std::string> args = {"--quiet",
                                   "run",
                                   run.input,
                                   "--method",
                                   run.method,
                                   "--loop",
                                   run.loop,
                                   "--seed",
                                   std::to_string(run.seed),
                                   "--threads",
                                   std::to_string(run.threads),
                                   "--out",
                                   run.out,
                                   "--overwrite"};  // a resumed bench redoes unfinished runs in place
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
  if (!o_.keep_maps && !report_run) fs::remove(run_dir / results::kMapPly);
  const std::size_t frames = manifest["counts"]["frames"].get<std::size_t>();
  const double seconds = manifest["wall_time_s"].get<double>();
  speed_[p.method->name].first += seconds;
  speed_[p.method->name].second += frames;
  run_seconds_ += seconds;
  const nlohmann::json& m =
      manifest.contains("metrics_odometry") ? manifest["metrics_odometry"] : nlohmann::json();
  if (!m.contains("ate_se3_m")) *failure = m.value("failure", std::string("no ATE in run.json"));
  return fmt::format(
      "{} frames in {:.1f} s ({:.1f} frames/s), ATE {}", frames, seconds, frames / std::max(seconds, 1e-9),
      m.contains("ate_se3_m") ? fmt::format("{:.3f} m", m["ate_se3_m"]["rmse"].get<double>()) : "-");
}

// BenchOptions::drop_sequences: the sequence goes once none of this pass's runs needs it.
void BenchRunner::DropFinishedSequence(const std::string& name) {
  if (!o_.drop_sequences || name == suite_.report_sequence || runs_left_[name] > 0) return;
  if (!fs::exists(SequenceDir(name))) return;
  RemoveSequence(SequenceDir(name));
  fmt::print("bench: sequence {} removed (--drop-sequences: its runs are done)\n", name);
  std::fflush(stdout);
}

void BenchRunner::FinishRun(const Pending& p, double t0, const std::string& failure,
                            const std::string& result, std::size_t index,
                            const std::vector<Pending>& pending) {
  WriteMarker(RunDir(p.spec), p.identity, failure, Now() - t0);
  --runs_left_[p.sequence->name];
  DropFinishedSequence(p.sequence->name);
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
      result = Summarise(p, RunInProcess(p, RequestFor(p)), &failure);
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
        const std::vector<std::string> args = {"--quiet", "eval",
                                               "run",     RunDir(p.spec).string(),
                                               "--gt",    SequenceDir(p.sequence->name).string()};
        children[SpawnLogged(self, args, log_of(p))] = {child.k, child.t0, true};
        continue;
      } catch (const std::exception& e) {
        failure = e.what();
      }
    } else {
      std::string error;
      const nlohmann::json manifest = results::ReadJsonFile(RunDir(p.spec) / results::kRunJson, &error);
      try {
        if (!manifest.is_object()) throw RuntimeError(error.empty() ? "absent or not an object" : error);
        result = Summarise(p, manifest, &failure);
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
    Pending p{spec, FindMethod(suite_, spec.method), FindSequence(suite_, spec.sequence), {}};
    p.identity = RunIdentity(spec, *p.method, SequenceParams(*p.sequence));
    if (RunComplete(RunDir(spec), p.identity)) {
      ++reused;
    } else {
      pending.push_back(p);
    }
  }
  if (planned_ == 0) reused_ = reused;  // a second pass (revised methods) finds this pass's runs complete
  runs_left_.clear();
  for (const Pending& p : pending) ++runs_left_[p.sequence->name];
  for (const SequenceSpec& s : suite_.sequences) DropFinishedSequence(s.name);  // all reused: not needed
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

}  // namespace pgff::experiments::bench
