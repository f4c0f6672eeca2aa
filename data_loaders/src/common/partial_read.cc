#include "common/partial_read.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <fstream>

namespace pgff::loaders::detail {

std::optional<std::size_t> ErrorLine(const std::filesystem::path& path, const std::string& message) {
  const std::string prefix = path.string() + ":";
  if (message.rfind(prefix, 0) != 0) return std::nullopt;
  std::size_t line = 0;
  const char* begin = message.data() + prefix.size();
  const char* end = message.data() + message.size();
  const auto [ptr, ec] = std::from_chars(begin, end, line);
  if (ec != std::errc() || ptr == begin || ptr == end || *ptr != ':' || line == 0) return std::nullopt;
  return line;
}

std::filesystem::path CopyFirstLines(const std::filesystem::path& path, std::size_t lines) {
  static std::atomic<int> counter{0};
  const std::filesystem::path out_path =
      std::filesystem::temp_directory_path() / fmt::format("pgff_prefix_{}_{}.txt", ::getpid(), counter++);
  std::ifstream in(path);
  std::ofstream out(out_path);
  std::string text;
  for (std::size_t i = 0; i < lines && std::getline(in, text); ++i) out << text << '\n';
  return out_path;
}

}  // namespace pgff::loaders::detail
