#include "pgff/batch/batch_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "pgff/common/error.h"
#include "pgff/results/atomic_file.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"

namespace pgff::batch {

namespace fs = std::filesystem;

const std::vector<std::string>& RunOptionFlags() {
  static const std::vector<std::string> flags = {
      "--format", "--config", "--preset",  "--method",          "--loop",         "--mode",
      "--frames", "--seed",   "--threads", "--point-time-unit", "--kitti-raw-imu", "--loop-descriptor"};
  return flags;
}

std::vector<std::string> CheckRunOptions(const std::vector<std::string>& tokens, const std::string& where,
                                         const fs::path& base_dir) {
  const std::vector<std::string>& flags = RunOptionFlags();
  std::vector<std::string> checked;
  for (std::size_t k = 0; k < tokens.size(); k += 2) {
    if (std::find(flags.begin(), flags.end(), tokens[k]) == flags.end()) {
      throw InputError(fmt::format("{}: '{}' is not a `pgff run` option a batch passes on (allowed: {})",
                                   where, tokens[k], fmt::join(flags, ", ")));
    }
    if (k + 1 >= tokens.size())
      throw InputError(fmt::format("{}: option {} expects a value", where, tokens[k]));
    checked.push_back(tokens[k]);
    checked.push_back(tokens[k] == "--config" ? (base_dir / tokens[k + 1]).lexically_normal().string()
                                              : tokens[k + 1]);
  }
  return checked;
}

std::vector<BatchLog> ReadListFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot read the list of logs", path.string()));
  const fs::path base = fs::absolute(path).parent_path();
  std::vector<BatchLog> logs;
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    BatchLog log;
    log.input = (base / tokens[0]).lexically_normal().string();
    log.overrides = CheckRunOptions({tokens.begin() + 1, tokens.end()},
                                    fmt::format("{}:{}", path.string(), line_number), base);
    logs.push_back(std::move(log));
  }
  if (logs.empty()) throw InputError(fmt::format("{}: no logs listed", path.string()));
  return logs;
}

std::vector<BatchLog> LogsFromArguments(const std::vector<std::string>& inputs) {
  std::vector<BatchLog> logs;
  for (const std::string& input : inputs)
    logs.push_back({fs::absolute(input).lexically_normal().string(), "", {}});
  return logs;
}

namespace {

std::string Sanitised(std::string name) {
  for (char& c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return name.empty() || name == "." || name == ".." ? "log" : name;
}

// The last component of a path, also for "dir/" (a folder log given with a trailing slash).
fs::path LastComponent(const std::string& input) {
  fs::path p = fs::path(input).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

}  // namespace

void AssignFolderNames(std::vector<BatchLog>& logs) {
  // Names the batch folder itself uses are taken from the start.
  std::set<std::string> taken = {kSlurmDir, kThumbnailsDir};
  for (BatchLog& log : logs) {
    const fs::path p = LastComponent(log.input);
    const std::string base =
        Sanitised(p.has_extension() && !p.stem().empty() ? p.stem().string() : p.filename().string());
    std::string name = base;
    if (taken.count(name) && !p.parent_path().filename().empty())
      name = Sanitised(p.parent_path().filename().string()) + "_" + base;
    const std::string stem = name;
    for (int k = 2; taken.count(name); ++k) name = fmt::format("{}-{}", stem, k);
    taken.insert(name);
    log.name = name;
  }
}

fs::path RunDir(const BatchPlan& plan, const BatchLog& log) {
  return plan.out / log.name;
}

fs::path ConsoleLog(const BatchPlan& plan, const BatchLog& log) {
  return plan.out / (log.name + ".log");
}

std::vector<std::string> RunArguments(const BatchPlan& plan, const BatchLog& log) {
  std::vector<std::string> options = plan.run_options;
  for (std::size_t k = 0; k + 1 < log.overrides.size(); k += 2) {
    const auto it = std::find(options.begin(), options.end(), log.overrides[k]);
    if (it != options.end() && (it - options.begin()) % 2 == 0) {
      *(it + 1) = log.overrides[k + 1];
    } else {
      options.push_back(log.overrides[k]);
      options.push_back(log.overrides[k + 1]);
    }
  }
  std::vector<std::string> args = {"--quiet", "run", log.input};
  args.insert(args.end(), options.begin(), options.end());
  args.push_back("--out");
  args.push_back(RunDir(plan, log).string());
  args.push_back("--overwrite");  // a log redone after a failure replaces its unfinished folder
  return args;
}

bool LogComplete(const BatchPlan& plan, const BatchLog& log) {
  const nlohmann::json run = results::ReadJsonFile(RunDir(plan, log) / results::kRunJson);
  if (!run.is_object() || run.value("status", std::string()) != "complete") return false;
  std::vector<std::string> command = {plan.pgff.string()};
  const std::vector<std::string> args = RunArguments(plan, log);
  command.insert(command.end(), args.begin(), args.end());
  return run.contains("command_line") && run["command_line"] == nlohmann::json(command);
}

void WritePlan(const BatchPlan& plan) {
  nlohmann::json logs = nlohmann::json::array();
  for (const BatchLog& log : plan.logs)
    logs.push_back({{"input", log.input}, {"name", log.name}, {"overrides", log.overrides}});
  const nlohmann::json j = {{"out", plan.out.string()},
                            {"pgff", plan.pgff.string()},
                            {"run_options", plan.run_options},
                            {"logs", logs}};
  fs::create_directories(plan.out);
  results::WriteFileAtomic(plan.out / kBatchPlanJson,
                           j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

BatchPlan ReadPlan(const fs::path& dir) {
  const fs::path path = dir / kBatchPlanJson;
  std::string error;
  const nlohmann::json j = results::ReadJsonFile(path, &error);
  if (!j.is_object()) {
    throw InputError(fmt::format("{}: {} (not a batch folder: `pgff batch` writes it)", path.string(),
                                 error.empty() ? "absent" : error));
  }
  try {
    BatchPlan plan;
    plan.out = fs::absolute(dir).lexically_normal();
    plan.pgff = j.at("pgff").get<std::string>();
    plan.run_options = j.at("run_options").get<std::vector<std::string>>();
    for (const nlohmann::json& l : j.at("logs"))
      plan.logs.push_back({l.at("input").get<std::string>(), l.at("name").get<std::string>(),
                           l.at("overrides").get<std::vector<std::string>>()});
    return plan;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a batch plan: {}", path.string(), e.what()));
  }
}

}  // namespace pgff::batch
