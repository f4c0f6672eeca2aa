#include "pgff/results/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "pgff/common/error.h"

namespace pgff::results {

namespace fs = std::filesystem;

fs::path TemporaryPathFor(const fs::path& path) {
  fs::path temporary = path;
  temporary += fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  return temporary;
}

void CommitAtomically(const fs::path& path, const std::function<void(const fs::path& temporary)>& write) {
  const fs::path temporary = TemporaryPathFor(path);
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);  // rename(2): atomic within one file system
  if (ec) {
    fs::remove(temporary, ec);
    throw RuntimeError(
        fmt::format("{}: cannot replace with the written file ({})", path.string(), ec.message()));
  }
}

void WriteFileAtomic(const fs::path& path, std::string_view content) {
  CommitAtomically(path, [&path, content](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out)
      throw RuntimeError(
          fmt::format("{}: cannot open for writing ({})", path.string(), std::strerror(errno)));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw RuntimeError(fmt::format("{}: write failed ({})", path.string(), std::strerror(errno)));
  });
}

}  // namespace pgff::results
