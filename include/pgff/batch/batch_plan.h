// The plan of a `pgff batch` (issue 24): which logs, the results folder of each under the batch folder, and
// the one `pgff run` command line per log that the local runner and the Slurm array task both execute.
// The plan is written to DIR/batch_plan.json so that `pgff batch --summarize DIR` (the Slurm summary job)
// and a resumed batch see the same logs and names.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgff::batch {

/// One log of a batch.
struct BatchLog {
  std::string input;                   ///< the log (file or folder), absolute
  std::string name;                    ///< its results folder under the batch folder
  std::vector<std::string> overrides;  ///< `pgff run` options of this log only (list file), "--flag value"
};

struct BatchPlan {
  std::filesystem::path out;             ///< the batch folder, absolute
  std::filesystem::path pgff;            ///< the executable every log runs with
  std::vector<std::string> run_options;  ///< `pgff run` options of every log, "--flag value" pairs
  std::vector<BatchLog> logs;
};

inline constexpr const char* kBatchPlanJson = "batch_plan.json";
inline constexpr const char* kBatchJson = "batch.json";
inline constexpr const char* kBatchHtml = "batch.html";
inline constexpr const char* kThumbnailsDir = "thumbnails";
inline constexpr const char* kSlurmDir = "slurm";

/// The options `pgff run` takes with one value that a batch passes through (all but --out, which is the
/// batch's).
const std::vector<std::string>& RunOptionFlags();

/// Checks that `tokens` are "--flag value" pairs of RunOptionFlags; `where` names them in the InputError
/// ("list.txt:3"). A --config value is made absolute against `base_dir` (task and local runs may start in
/// other folders).
std::vector<std::string> CheckRunOptions(const std::vector<std::string>& tokens, const std::string& where,
                                         const std::filesystem::path& base_dir);

/// The list file: one log per line, then that log's own run options ("logs/a.bag --frames 0:200");
/// blank lines and lines starting with '#' are skipped; relative paths are relative to the file's folder.
/// Throws InputError naming the file and line.
std::vector<BatchLog> ReadListFile(const std::filesystem::path& path);

/// Logs given as arguments (relative to the current folder).
std::vector<BatchLog> LogsFromArguments(const std::vector<std::string>& inputs);

/// Folder names from the logs' names (the file name without its extension, characters outside
/// [A-Za-z0-9._-] replaced by '_'); a name taken by an earlier log gets its parent folder's name in front,
/// then "-2", "-3", ... until unique. Deterministic in list order.
void AssignFolderNames(std::vector<BatchLog>& logs);

std::filesystem::path RunDir(const BatchPlan& plan, const BatchLog& log);
/// The log's console output (stdout and stderr of its `pgff run`): DIR/<name>.log.
std::filesystem::path ConsoleLog(const BatchPlan& plan, const BatchLog& log);

/// The arguments after the executable: `--quiet run INPUT <run options> <overrides> --out DIR/<name>`,
/// an override replacing the batch's value of the same flag.
std::vector<std::string> RunArguments(const BatchPlan& plan, const BatchLog& log);

/// True when the log's folder holds a run.json with status "complete" whose command line is this plan's
/// (executable and RunArguments): such a log is skipped by a resumed batch.
bool LogComplete(const BatchPlan& plan, const BatchLog& log);

void WritePlan(const BatchPlan& plan);
/// DIR/batch_plan.json; InputError naming the file when it is absent or not a plan.
BatchPlan ReadPlan(const std::filesystem::path& dir);

}  // namespace pgff::batch
