#include "common/file_list.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool AllDigits(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

std::vector<fs::path> ListFiles(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (Lower(it->path().extension().string()) != extension) continue;
    // A FIFO or device named like a scan is refused by name, not skipped without a word.
    RequireRegularFile(it->path());
    files.push_back(it->path());
  }
  if (ec) throw InputError(fmt::format("{}: cannot list the folder: {}", dir.string(), ec.message()));
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<std::int64_t> NumericStem(const fs::path& path) {
  const std::string stem = path.stem().string();
  if (!AllDigits(stem) || stem.size() > 18) return std::nullopt;
  std::int64_t value = 0;
  std::from_chars(stem.data(), stem.data() + stem.size(), value);
  return value;
}

std::optional<TimeNs> StampFromFileName(const fs::path& path) {
  const std::string stem = path.stem().string();
  if (stem.find('.') != std::string::npos) {
    const std::optional<TimeNs> seconds = ParseSecondsToNs(stem);
    if (seconds && *seconds > 0) return seconds;
    return std::nullopt;
  }
  if (!AllDigits(stem)) return std::nullopt;
  std::int64_t value = 0;
  if (stem.size() > 19) return std::nullopt;
  const auto [ptr, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), value);
  if (ec != std::errc()) return std::nullopt;
  switch (stem.size()) {
    case 10:
      return value * 1'000'000'000;
    case 13:
      return value * 1'000'000;
    case 16:
      return value * 1'000;
    case 19:
      return value;
    default:
      return std::nullopt;
  }
}

std::optional<TimeNs> MedianPeriod(const std::vector<TimeNs>& stamps_ns) {
  std::vector<TimeNs> gaps;
  for (std::size_t i = 1; i < stamps_ns.size(); ++i) {
    if (stamps_ns[i] > stamps_ns[i - 1]) gaps.push_back(stamps_ns[i] - stamps_ns[i - 1]);
  }
  if (gaps.empty()) return std::nullopt;
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

std::optional<fs::path> FirstExisting(const std::vector<fs::path>& candidates) {
  for (const fs::path& p : candidates) {
    if (fs::exists(p)) return p;
  }
  return std::nullopt;
}

}  // namespace pgff::loaders
