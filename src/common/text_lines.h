// Line-oriented reading of whitespace-separated text files (trajectory and times files), private to the
// eval module. Blank lines and lines whose first non-blank character is '#' are skipped and counted.
// Every error is an InputError "file:line: expected ..., found ...".
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pgff::detail {

/// One data line: its 1-based number in the file and its fields (views into the reader's buffer, valid
/// until the next call of Next).
struct DataLine {
  std::size_t number = 0;
  std::vector<std::string_view> fields;
};

class LineReader {
 public:
  /// Opens the file; throws InputError naming it when it cannot be read.
  explicit LineReader(const std::filesystem::path& path);

  /// Reads the next data line; false at the end of the file.
  bool Next(DataLine& line);

  /// Throws InputError "<file>:<line>: <what>".
  [[noreturn]] void Fail(std::size_t line_number, std::string_view what) const;

  /// The number in field `index` of `line`; throws naming the field and the token when it is not a finite
  /// number.
  double Number(const DataLine& line, std::size_t index) const;

  const std::string& Name() const { return name_; }
  std::size_t SkippedLines() const { return skipped_lines_; }

 private:
  std::string name_;
  std::ifstream stream_;
  std::string buffer_;
  std::size_t line_number_ = 0;
  std::size_t skipped_lines_ = 0;
};

/// A finite decimal or scientific number (a leading '+' is accepted); nullopt otherwise.
std::optional<double> ParseDouble(std::string_view text);

/// "1st", "2nd", "3rd", "4th", ... for messages that name a field.
std::string Ordinal(std::size_t n);

/// Appends `value` in the shortest form that reads back to the same double.
void AppendNumber(std::string& out, double value);

/// Writes `content` to `path`, replacing the file; throws RuntimeError naming the file on failure.
void WriteTextFile(const std::filesystem::path& path, std::string_view content);

}  // namespace pgff::detail
