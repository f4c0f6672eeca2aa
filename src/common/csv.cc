#include "pgff/common/csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "pgff/common/error.h"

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
  return column >= 0 && static_cast<std::size_t>(column) < r.size() ? r[static_cast<std::size_t>(column)] : kEmpty;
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

}  // namespace pgff
