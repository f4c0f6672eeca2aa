#include "text_lines.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <iterator>

#include "pgff/common/error.h"

namespace pgff::detail {

namespace {

void SplitFields(std::string_view text, std::vector<std::string_view>& fields) {
  fields.clear();
  constexpr std::string_view kBlanks = " \t\r\v\f";
  std::size_t pos = text.find_first_not_of(kBlanks);
  while (pos != std::string_view::npos) {
    const std::size_t end = text.find_first_of(kBlanks, pos);
    fields.push_back(text.substr(pos, end == std::string_view::npos ? text.npos : end - pos));
    pos = end == std::string_view::npos ? end : text.find_first_not_of(kBlanks, end);
  }
}

}  // namespace

LineReader::LineReader(const std::filesystem::path& path) : name_(path.string()), stream_(path) {
  if (std::filesystem::is_directory(path))
    throw InputError(fmt::format("{}: expected a file, found a folder", name_));
  if (!stream_) throw InputError(fmt::format("{}: cannot open the file for reading", name_));
}

bool LineReader::Next(DataLine& line) {
  while (std::getline(stream_, buffer_)) {
    ++line_number_;
    SplitFields(buffer_, line.fields);
    if (line.fields.empty() || line.fields.front().front() == '#') {
      ++skipped_lines_;
      continue;
    }
    line.number = line_number_;
    return true;
  }
  if (stream_.bad()) throw InputError(fmt::format("{}:{}: read error", name_, line_number_ + 1));
  return false;
}

void LineReader::Fail(std::size_t line_number, std::string_view what) const {
  throw InputError(fmt::format("{}:{}: {}", name_, line_number, what));
}

double LineReader::Number(const DataLine& line, std::size_t index) const {
  const std::optional<double> value = ParseDouble(line.fields[index]);
  if (!value) {
    Fail(line.number, fmt::format("expected a number in the {} field, found '{}'", Ordinal(index + 1),
                                  line.fields[index]));
  }
  return *value;
}

std::optional<double> ParseDouble(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string Ordinal(std::size_t n) {
  const std::size_t tens = n % 100;
  const std::size_t ones = n % 10;
  const char* suffix = "th";
  if (tens < 11 || tens > 13) {
    if (ones == 1) suffix = "st";
    if (ones == 2) suffix = "nd";
    if (ones == 3) suffix = "rd";
  }
  return fmt::format("{}{}", n, suffix);
}

void AppendNumber(std::string& out, double value) {
  if (value == 0.0) value = 0.0;  // no "-0"
  fmt::format_to(std::back_inserter(out), "{}", value);
}

void WriteTextFile(const std::filesystem::path& path, std::string_view content) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  if (!stream) throw RuntimeError(fmt::format("{}: cannot open the file for writing", path.string()));
  stream.write(content.data(), static_cast<std::streamsize>(content.size()));
  stream.close();
  if (!stream) throw RuntimeError(fmt::format("{}: write failed (disk full?)", path.string()));
}

}  // namespace pgff::detail
