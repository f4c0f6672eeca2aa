// Line-oriented reading of whitespace-separated text files (trajectory and times files), private to the
// eval module: the eval modules' view of pgff::TextTable (pgff/common/text_table.h), which skips and counts
// blank and '#' lines and makes every error an InputError "file:line: expected ..., found ...".
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pgff/common/text_table.h"

namespace pgff::detail {

using ::pgff::Ordinal;
using ::pgff::ParseDouble;

/// One data line: its 1-based number in the file and its fields (views into the reader's buffer, valid
/// until the next call of Next).
struct DataLine {
  std::size_t number = 0;
  std::vector<std::string_view> fields;
};

class LineReader {
 public:
  /// Opens the file; throws InputError naming it when it cannot be read.
  explicit LineReader(const std::filesystem::path& path) : table_(path), name_(path.string()) {}

  /// Reads the next data line; false at the end of the file.
  bool Next(DataLine& line);

  /// Throws InputError "<file>:<line>: <what>".
  [[noreturn]] void Fail(std::size_t line_number, std::string_view what) const {
    table_.Fail(line_number, what);
  }

  /// The number in field `index` of `line`; throws naming the field and the token when it is not a finite
  /// number.
  double Number(const DataLine& line, std::size_t index) const;

  const std::string& Name() const { return name_; }
  std::size_t SkippedLines() const { return table_.SkippedLines(); }

 private:
  TextTable table_;
  std::string name_;
};

/// Appends `value` in the shortest form that reads back to the same double.
void AppendNumber(std::string& out, double value);

/// Writes `content` to `path`, replacing the file; throws RuntimeError naming the file on failure.
void WriteTextFile(const std::filesystem::path& path, std::string_view content);

}  // namespace pgff::detail
