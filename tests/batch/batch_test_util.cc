#include "batch_test_util.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace pgff::test {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json ReadJsonText(const fs::path& p) {
  return nlohmann::json::parse(ReadText(p));
}

int RunPgff(const std::string& args, std::string* log) {
  const fs::path log_file = fs::temp_directory_path() / fmt::format("pgff_batch_e2e_{}.log", ::getpid());
  const std::string command = fmt::format("{} {} > {} 2>&1", PGFF_BINARY, args, log_file.string());
  const int status = std::system(command.c_str());
  *log = ReadText(log_file);
  fs::remove(log_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void SimulateCorridor(const fs::path& dir, int seed, double duration_s) {
  std::string log;
  const int code = RunPgff(fmt::format("--quiet simulate --world corridor --duration {} --seed {} --out {}",
                                       duration_s, seed, dir.string()),
                           &log);
  if (code != 0) throw std::runtime_error("simulate failed: " + log);
}

namespace {

bool IsTimingKey(const std::string& key) {
  return key.find("wall_time") != std::string::npos || key.find("ms_") != std::string::npos ||
         key.find("_ms") != std::string::npos || key.find("seconds") != std::string::npos;
}

// frames.csv without its ms_* columns.
std::string FramesWithoutTiming(const std::string& csv) {
  std::stringstream in(csv), out;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::stringstream fields(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (keep.empty())
      for (const std::string& c : cells) keep.push_back(c.rfind("ms_", 0) != 0);
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (k >= keep.size() || keep[k]) out << cells[k] << ',';
    out << '\n';
  }
  return out.str();
}

std::set<std::string> Files(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.insert(fs::relative(e.path(), dir).string());
  return files;
}

}  // namespace

nlohmann::json WithoutTiming(nlohmann::json j) {
  if (j.is_array()) {
    for (nlohmann::json& element : j) element = WithoutTiming(element);
    return j;
  }
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (auto& [key, value] : j.items())
    if (!IsTimingKey(key)) out[key] = WithoutTiming(value);
  return out;
}

std::string CompareRunFolders(const fs::path& a, const fs::path& b) {
  if (!fs::is_directory(a) || !fs::is_directory(b))
    return fmt::format("{} or {} is not a folder", a.string(), b.string());
  const std::set<std::string> files_a = Files(a), files_b = Files(b);
  if (files_a != files_b)
    return fmt::format("files differ: {} vs {}", fmt::join(files_a, " "), fmt::join(files_b, " "));
  std::string differences;
  for (const std::string& f : files_a) {
    const std::string ta = ReadText(a / f), tb = ReadText(b / f);
    bool same = ta == tb;
    if (f == "run.json")
      same = WithoutTiming(nlohmann::json::parse(ta)) == WithoutTiming(nlohmann::json::parse(tb));
    if (f == "frames.csv") same = FramesWithoutTiming(ta) == FramesWithoutTiming(tb);
    if (!same) differences += f + " differs; ";
  }
  return differences;
}

}  // namespace pgff::test
