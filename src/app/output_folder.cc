// The results folder before a run writes into it (issue 25): never inside the input, never a mix of two
// runs' files.
#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "pgff/app/run_folder.h"
#include "pgff/common/error.h"
#include "pgff/results/layout.h"

namespace pgff {

namespace fs = std::filesystem;

namespace {

// a is b or a folder below b (both made absolute and free of "..", symlinks resolved where they exist).
bool IsSameOrInside(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const fs::path inner = fs::weakly_canonical(fs::absolute(a), ec);
  const fs::path outer = fs::weakly_canonical(fs::absolute(b), ec);
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // the trailing "" of "dir/"
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// pgff's own entries in dir: the outputs a run writes, then the temporary files of a killed writer.
std::vector<fs::path> EarlierOutputs(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const std::string& name : results::RunOutputNames()) {
    if (fs::exists(fs::symlink_status(dir / name, ec))) found.push_back(dir / name);
  }
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (results::IsTemporaryOutputName(e.path().filename().string())) found.push_back(e.path());
  }
  return found;
}

}  // namespace

void PrepareOutputFolder(const fs::path& out, const fs::path& input, ExistingOutputs existing) {
  std::error_code ec;
  if (fs::is_directory(input, ec) && IsSameOrInside(out, input)) {
    throw InputError(
        fmt::format("--out {}: inside the input folder {} (its files would be overwritten); "
                    "choose a folder outside it",
                    out.string(), input.string()));
  }
  if (!fs::is_directory(out, ec)) return;
  const std::vector<fs::path> earlier = EarlierOutputs(out);
  if (earlier.empty()) return;
  if (existing == ExistingOutputs::kRefuse) {
    throw InputError(
        fmt::format("--out {}: holds the outputs of another run ({}{}); pass --overwrite to "
                    "replace them, or choose another folder",
                    out.string(), earlier.front().filename().string(),
                    earlier.size() > 1 ? fmt::format(" and {} more", earlier.size() - 1) : ""));
  }
  for (const fs::path& p : earlier) {  // run.json first (RunOutputNames): the folder says "incomplete"
    fs::remove_all(p, ec);
    if (ec)
      throw RuntimeError(
          fmt::format("{}: cannot remove the earlier run's file ({})", p.string(), ec.message()));
  }
}

}  // namespace pgff
