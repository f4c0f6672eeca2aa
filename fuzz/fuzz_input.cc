#include "fuzz_input.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <system_error>

namespace pgff::fuzz {

namespace fs = std::filesystem;

namespace {

void RemoveScratch() {
  std::error_code ignored;
  fs::remove_all(ScratchDir(), ignored);
}

}  // namespace

// Never destroyed: a function-local static path would be destroyed before the atexit handler registered
// while it was being built runs, and RemoveScratch would then remove nothing. PGFF_FUZZ_SCRATCH names the
// folder outright: the smoke run gives each harness a path of the same length on every machine (the
// path's length reaches the coverage through the readers' error messages, and the smoke run must
// follow the same inputs everywhere).
const fs::path& ScratchDir() {
  static const fs::path* const dir = [] {
    const char* fixed = std::getenv("PGFF_FUZZ_SCRATCH");
    auto* path = fixed != nullptr && *fixed != '\0'
                     ? new fs::path(fixed)
                     : new fs::path(fs::temp_directory_path() / ("pgff-fuzz-" + std::to_string(::getpid())));
    fs::create_directories(*path);
    std::atexit(RemoveScratch);
    return path;
  }();
  return *dir;
}

fs::path WriteInput(Bytes bytes, const fs::path& relative_path) {
  const fs::path path = ScratchDir() / relative_path;
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

Bytes TakePrefixed(Bytes& rest) {
  if (rest.size() < 2) {
    rest = {};
    return {};
  }
  const std::size_t claimed = rest[0] | (std::size_t{rest[1]} << 8);
  const std::size_t size = std::min(claimed, rest.size() - 2);
  const Bytes part = rest.subspan(2, size);
  rest = rest.subspan(2 + size);
  return part;
}

}  // namespace pgff::fuzz
