#include "pgff/common/input_file.h"

#include <fmt/format.h>

#include "pgff/common/error.h"

namespace pgff {

namespace fs = std::filesystem;

namespace {

const char* KindName(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

}  // namespace

void RequireRegularFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows symlinks: a link to /dev/zero is a device
  if (status.type() == fs::file_type::not_found || status.type() == fs::file_type::regular) return;
  if (ec && status.type() == fs::file_type::none) return;  // unreadable: the caller's open says so
  throw InputError(fmt::format("{}: expected a regular file, found {} (refused: it could block or never end)",
                               path.string(), KindName(status.type())));
}

std::uintmax_t RegularFileSize(const fs::path& path) {
  RequireRegularFile(path);
  if (!fs::exists(path)) throw InputError(fmt::format("{}: cannot open (no such file)", path.string()));
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(fmt::format("{}: cannot read its size ({})", path.string(), ec.message()));
  return size;
}

std::uintmax_t RequireFileAtMost(const fs::path& path, std::uintmax_t max_bytes, std::string_view what) {
  const std::uintmax_t size = RegularFileSize(path);
  if (size > max_bytes) {
    throw InputError(fmt::format("{}: {} bytes is more than the {} bytes allowed for {}", path.string(), size,
                                 max_bytes, what));
  }
  return size;
}

}  // namespace pgff
