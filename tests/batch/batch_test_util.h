// Helpers of the batch e2e tests: the pgff binary, simulated logs, and the comparison of two run folders
// that ignores only timing.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgff::test {

std::string ReadText(const std::filesystem::path& p);
nlohmann::json ReadJsonText(const std::filesystem::path& p);

/// Runs the pgff binary with `args` (a shell word list); the exit code, the combined output in *log.
int RunPgff(const std::string& args, std::string* log);

/// `pgff simulate --world corridor --duration <s> --seed <seed> --out <dir>` (about 1 s per 5 s simulated).
void SimulateCorridor(const std::filesystem::path& dir, int seed, double duration_s);

/// run.json without its timing fields (wall_time_s, *_ms*, ms_per_frame, ...).
nlohmann::json WithoutTiming(nlohmann::json j);

/// Every difference between two run folders, in words ("" = identical): the same files; each file
/// byte-identical except run.json (compared WithoutTiming) and frames.csv (its ms_* columns left out).
std::string CompareRunFolders(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace pgff::test
