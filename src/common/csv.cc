#include "pgff/common/csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

int CsvTable::Column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

const std::string& CsvTable::Field(std::size_t row, int column) const {
  static const std::string kEmpty;
  const std::vector<std::string>& r = rows.at(row);
  return column >= 0 && static_cast<std::size_t>(column) < r.size() ? r[static_cast<std::size_t>(column)]
                                                                    : kEmpty;
}

namespace {

// std::stod / std::stoll of the whole field; InputError naming file, line and column otherwise.
template <class T, class Parse>
T ParseField(const CsvTable& t, std::size_t row, int column, const char* expected, Parse parse) {
  const std::string& s = t.Field(row, column);
  const auto fail = [&] {
    const std::string name = column >= 0 && static_cast<std::size_t>(column) < t.header.size()
                                 ? t.header[static_cast<std::size_t>(column)]
                                 : fmt::format("{}", column + 1);
    return InputError(fmt::format("{}:{}: column {} is '{}', expected {}", t.path.string(),
                                  t.line_numbers.at(row), name, s, expected));
  };
  try {
    std::size_t used = 0;
    const T v = parse(s, &used);
    if (used != s.size()) throw fail();
    return v;
  } catch (const std::logic_error&) {  // invalid_argument, out_of_range
    throw fail();
  }
}

}  // namespace

double CsvTable::Number(std::size_t row, int column) const {
  return ParseField<double>(*this, row, column, "a number",
                            [](const std::string& s, std::size_t* used) { return std::stod(s, used); });
}

long long CsvTable::Integer(std::size_t row, int column) const {
  return ParseField<long long>(*this, row, column, "an integer",
                               [](const std::string& s, std::size_t* used) { return std::stoll(s, used); });
}

CsvTable ReadCsvTable(const std::filesystem::path& path) {
  RequireRegularFile(path);
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  CsvTable table;
  table.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty() || line == "\r")
    throw InputError(fmt::format("{}: empty, expected a header line", path.string()));
  table.header = SplitCsvLine(line);
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") continue;
    table.rows.push_back(SplitCsvLine(line));
    table.line_numbers.push_back(line_no);
  }
  return table;
}

CsvReader::CsvReader(const std::filesystem::path& path, std::vector<std::string> expected_header,
                     CsvHeader header)
    : path_((RequireRegularFile(path), path)), in_(path), header_(std::move(expected_header)) {
  if (!in_) throw InputError(fmt::format("{}: cannot open", path_.string()));
  if (header == CsvHeader::kNone) return;
  std::string line;
  if (!std::getline(in_, line))
    throw InputError(fmt::format("{}:1: empty file, expected a header", path_.string()));
  line_ = 1;
  if (SplitCsvLine(line) != header_) {
    throw InputError(fmt::format("{}:1: expected the header '{}', found '{}'", path_.string(),
                                 fmt::join(header_, ","), line));
  }
}

bool CsvReader::NextRow() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (line.empty() || line == "\r") continue;
    fields_ = SplitCsvLine(line);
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

}  // namespace pgff
