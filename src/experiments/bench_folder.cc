#include "bench_folder.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "pgff/common/error.h"
#include "pgff/experiments/run_record.h"
#include "pgff/features/params.h"

#ifndef PGFF_SHARED_DATA_DIR_DEFAULT
#define PGFF_SHARED_DATA_DIR_DEFAULT ""
#endif

namespace pgff::experiments::bench {

namespace {

fs::path SharedDataDir(const BenchOptions& o) {
  if (!o.shared_data.empty()) return o.shared_data;
  if (const char* env = std::getenv("PGFF_SHARED_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return PGFF_SHARED_DATA_DIR_DEFAULT;
}

}  // namespace

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void WriteJson(const fs::path& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  if (!out) throw RuntimeError(fmt::format("{}: cannot write", path.string()));
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return in ? nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false) : nlohmann::json();
}

SuiteSpec PrepareSuite(const BenchOptions& o) {
  const fs::path shared = SharedDataDir(o);
  SuiteSpec suite = MakeSuite(o.suite, shared.empty() ? fs::path() : shared / "trajectories" / "kitti_gt");
  SelectInSuite(suite, o.methods, o.sequences, o.runs);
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
  WriteJson(out / "suite.json", ToJson(suite));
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
  nlohmann::json method = ToJson(m);
  method.erase("label");          // a row label
  method.erase("deterministic");  // how many runs are made, not how one is made
  return {{"run", ToJson(run)}, {"method", method}, {"sequence", sequence_params}};
}

bool RunComplete(const fs::path& run_dir, const nlohmann::json& identity) {
  const nlohmann::json marker = ReadJson(run_dir / kRunMarker);
  return marker.is_object() && marker.value("status", "") == "ok" && marker["identity"] == identity;
}

FolderLock::FolderLock(const fs::path& out) {
  fs::create_directories(out);
  const fs::path path = out / "bench.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RuntimeError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw InputError(
        fmt::format("{} is in use by another pgff bench (it holds {}): wait for it to end or "
                    "use another --out",
                    out.string(), path.string()));
  }
}

FolderLock::~FolderLock() {
  ::close(fd_);
}

}  // namespace pgff::experiments::bench
