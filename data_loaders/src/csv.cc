#include "csv.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!out.empty() && !out.back().empty() && out.back().back() == '\r') out.back().pop_back();
  return out;
}

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& path, std::vector<std::string> expected_header,
                     CsvHeader header)
    : path_(path), in_(path), header_(std::move(expected_header)) {
  if (!in_) throw InputError(fmt::format("{}: cannot open", path_.string()));
  if (header == CsvHeader::kNone) return;
  std::string line;
  if (!std::getline(in_, line))
    throw InputError(fmt::format("{}:1: empty file, expected a header", path_.string()));
  line_ = 1;
  if (Split(line) != header_) {
    throw InputError(fmt::format("{}:1: expected the header '{}', found '{}'", path_.string(),
                                 fmt::join(header_, ","), line));
  }
}

bool CsvReader::NextRow() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (line.empty() || line == "\r") continue;
    fields_ = Split(line);
    if (fields_.size() != header_.size()) {
      throw InputError(fmt::format("{}:{}: expected {} comma-separated fields ({}), found {}", path_.string(),
                                   line_, header_.size(), fmt::join(header_, ","), fields_.size()));
    }
    return true;
  }
  return false;
}

void CsvReader::Fail(std::size_t column, const char* expected) const {
  throw InputError(fmt::format("{}:{}: column '{}': expected {}, found '{}'", path_.string(), line_,
                               header_[column], expected, fields_[column]));
}

double CsvReader::Double(std::size_t column) const {
  const std::string& text = fields_[column];
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value))
    Fail(column, "a finite number");
  return value;
}

double CsvReader::DoubleOrNan(std::size_t column) const {
  std::string text = fields_[column];
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (text == "nan" || text == "-nan") return std::numeric_limits<double>::quiet_NaN();
  return Double(column);
}

std::int64_t CsvReader::Int64(std::size_t column) const {
  const std::string& text = fields_[column];
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) Fail(column, "an integer");
  return value;
}

std::size_t CsvReader::Index(std::size_t column) const {
  const std::int64_t value = Int64(column);
  if (value < 0) Fail(column, "a non-negative integer");
  return static_cast<std::size_t>(value);
}

}  // namespace pgff::loaders
