#include "pgff/batch/slurm.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "pgff/batch/batch_runner.h"
#include "pgff/common/error.h"
#include "pgff/experiments/subprocess.h"
#include "pgff/results/atomic_file.h"

namespace pgff::batch {

namespace fs = std::filesystem;

std::string ShellQuoted(const std::string& word) {
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

namespace {

std::string Header(const std::string& job_name, const fs::path& output, const SlurmOptions& o, bool task) {
  std::string h =
      fmt::format("#!/bin/bash\n#SBATCH --job-name={}\n#SBATCH --output={}\n", job_name, output.string());
  if (!o.partition.empty()) h += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.time.empty()) h += fmt::format("#SBATCH --time={}\n", o.time);
  if (!o.mem.empty()) h += fmt::format("#SBATCH --mem={}\n", o.mem);
  if (task && o.cpus > 0) h += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus);
  return h;
}

fs::path FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  throw RuntimeError(
      fmt::format("{} not found on PATH: `pgff batch --slurm` submits with Slurm's {} "
                  "(--dry-run writes the scripts only)",
                  program, program));
}

// `sbatch --parsable [more] script`; returns the job id (sbatch prints "id" or "id;cluster").
std::string Submit(const fs::path& script, const std::vector<std::string>& more) {
  const fs::path sbatch = FindOnPath("sbatch");
  const fs::path output = script.string() + ".sbatch.txt";
  fs::remove(output);
  std::vector<std::string> args = {"--parsable"};
  args.insert(args.end(), more.begin(), more.end());
  args.push_back(script.string());
  const experiments::ChildExit exit =
      experiments::WaitForChild(experiments::SpawnLogged(sbatch, args, output));
  std::ifstream in(output);
  std::string first;
  std::getline(in, first);
  if (!exit.ok || first.empty() || first.find_first_not_of("0123456789;") != std::string::npos) {
    throw RuntimeError(fmt::format("sbatch {} failed ({}): {}", script.string(), exit.description,
                                   experiments::ErrorLine(output)));
  }
  return first.substr(0, first.find(';'));
}

void WriteScript(const fs::path& path, const std::string& text) {
  results::WriteFileAtomic(path, text);
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

}  // namespace

std::string ArrayScript(const BatchPlan& plan, const std::vector<std::size_t>& tasks, const SlurmOptions& o) {
  std::string s = Header("pgff-batch", plan.out / kSlurmDir / "task_%a.out", o, true);
  std::string indices;
  for (const std::size_t k : tasks) {
    if (!indices.empty()) indices += ',';
    indices += std::to_string(k);
  }
  s += fmt::format("#SBATCH --array={}\n", indices);
  s += "# Written by `pgff batch --slurm`: task i maps log i of batch_plan.json with the same `pgff run`\n"
       "# command line as the local batch; its console goes to the log's .log file, as locally.\n"
       "set -u\ncase \"${SLURM_ARRAY_TASK_ID}\" in\n";
  for (const std::size_t k : tasks) {
    const BatchLog& log = plan.logs[k];
    std::string command = ShellQuoted(plan.pgff.string());
    for (const std::string& a : RunArguments(plan, log)) {
      command += ' ';
      command += ShellQuoted(a);
    }
    s += fmt::format("  {}) dir={}; log={}; command=({}) ;;\n", k, ShellQuoted(RunDir(plan, log).string()),
                     ShellQuoted(ConsoleLog(plan, log).string()), command);
  }
  s += "  *) echo \"pgff batch: no log for task ${SLURM_ARRAY_TASK_ID}\" >&2; exit 2 ;;\nesac\n"
       "rm -rf -- \"$dir\" \"$log\"\n"
       "\"${command[@]}\" >\"$log\" 2>&1\nstatus=$?\n"
       "if [ \"$status\" -ne 0 ]; then echo \"pgff batch: exit status $status\" >>\"$log\"; fi\n"
       "exit \"$status\"\n";
  return s;
}

std::string SummaryScript(const BatchPlan& plan, const SlurmOptions& o) {
  std::string s = Header("pgff-batch-summary", plan.out / kSlurmDir / "summary.out", o, false);
  s += "# Written by `pgff batch --slurm`: batch.json and batch.html once every task has ended.\n";
  s += fmt::format("exec {} --quiet batch --summarize {}\n", ShellQuoted(plan.pgff.string()),
                   ShellQuoted(plan.out.string()));
  return s;
}

SlurmSubmission SubmitToSlurm(const BatchPlan& plan, const SlurmOptions& o) {
  WritePlan(plan);
  SlurmSubmission sub;
  const fs::path dir = plan.out / kSlurmDir;
  fs::create_directories(dir);
  sub.tasks = PendingLogs(plan);
  sub.summary_script = dir / "batch_summary.sh";
  WriteScript(sub.summary_script, SummaryScript(plan, o));
  if (!sub.tasks.empty()) {
    sub.array_script = dir / "batch_array.sh";
    WriteScript(sub.array_script, ArrayScript(plan, sub.tasks, o));
  }
  if (o.dry_run) return sub;
  if (!sub.tasks.empty()) sub.array_job_id = Submit(sub.array_script, {});
  sub.summary_job_id =
      Submit(sub.summary_script,
             sub.array_job_id.empty()
                 ? std::vector<std::string>{}
                 : std::vector<std::string>{fmt::format("--dependency=afterany:{}", sub.array_job_id)});
  return sub;
}

}  // namespace pgff::batch
