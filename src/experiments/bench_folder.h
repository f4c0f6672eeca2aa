// `pgff bench`'s output folder (layout in pgff/experiments/bench_runner.h): the suite selection, its
// suite.json, the methods' config files, the run markers and the folder lock. Private to the module.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "pgff/experiments/bench_runner.h"
#include "pgff/experiments/suite.h"

namespace pgff::experiments::bench {

namespace fs = std::filesystem;

/// Seconds on the steady clock.
double Now();
void WriteJson(const fs::path& path, const nlohmann::json& j);
/// The file's JSON, or null when it is missing or unreadable.
nlohmann::json ReadJson(const fs::path& path);
/// The suite of the options with their selection and --duration applied; InputError when nothing is left.
SuiteSpec PrepareSuite(const BenchOptions& o);
/// suite.json: the suite the tables describe. A folder of another suite is refused (its runs would mix).
void WriteSuiteJson(const fs::path& out, const SuiteSpec& suite);
/// The ablations' config overrides (the other methods need none: empty path).
fs::path MethodConfig(const fs::path& out, const MethodSpec& m);
/// What a run folder must have been made with to be reused.
nlohmann::json RunIdentity(const RunSpec& run, const MethodSpec& m, const nlohmann::json& sequence_params);
bool RunComplete(const fs::path& run_dir, const nlohmann::json& identity);

// One `pgff bench` per output folder at a time: two would rewrite each other's suite.json and tables (a
// second invocation on a folder in use read the first's suite.json and failed on its missing runs).
// flock on OUT/bench.lock, released when the process ends, so a killed bench leaves no stale lock; not
// inherited by the --jobs children (O_CLOEXEC).
class FolderLock {
 public:
  explicit FolderLock(const fs::path& out);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace pgff::experiments::bench
