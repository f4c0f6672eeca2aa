// The one reader of whitespace-separated text tables: trajectories (TUM, KITTI) and times files in eval,
// KITTI raw OXTS and timestamps, the simulator's imu.txt and calib files in the loaders. One record per
// line; blank lines and lines whose first field starts with '#' are skipped and counted. Every error is an
// InputError "file:line: expected ..., found ...".
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pgff {

class TextTable {
 public:
  /// Opens `path`; a folder or an unreadable file is an InputError naming it. With columns > 0 every data
  /// line must have that many fields. `layout` names the fields in messages (e.g. "t wx wy wz ax ay az");
  /// without one, messages name a field by its position ("the 2nd field").
  explicit TextTable(const std::filesystem::path& path, std::size_t columns = 0, std::string layout = "");

  /// Advances to the next data line; false at the end. Throws when the field count is wrong.
  bool Next();
  std::size_t Size() const { return fields_.size(); }
  std::string_view Field(std::size_t i) const { return fields_[i]; }
  /// The fields of the current line (views into the reader's buffer, valid until the next call of Next).
  const std::vector<std::string_view>& Fields() const { return fields_; }
  /// Field i as a finite number; throws naming the line, the field and the token otherwise.
  double Number(std::size_t i) const;
  /// The whole current line (without the line break).
  const std::string& Line() const { return line_text_; }
  /// 1-based number of the current line in the file.
  std::size_t line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }
  /// Blank and comment lines skipped so far.
  std::size_t SkippedLines() const { return skipped_lines_; }
  /// Throws InputError "<file>:<line>: <what>" for the current line.
  [[noreturn]] void Fail(std::string_view what) const;
  /// Throws InputError "<file>:<line_number>: <what>".
  [[noreturn]] void Fail(std::size_t line_number, std::string_view what) const;

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::size_t columns_;
  std::string layout_;
  std::string line_text_;
  std::vector<std::string_view> fields_;
  std::size_t line_ = 0;
  std::size_t skipped_lines_ = 0;
};

/// A finite decimal or scientific number (a leading '+' is accepted); nullopt otherwise.
std::optional<double> ParseDouble(std::string_view text);

/// "1st", "2nd", "3rd", "4th", ... for messages that name a field.
std::string Ordinal(std::size_t n);

}  // namespace pgff
