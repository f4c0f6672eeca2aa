// Minimal strict CSV reading for the loaders: a header that must match, comma-separated fields, typed
// access whose errors name the file, the line and the column.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pgff::loaders {

/// Whether the file starts with a header line (checked against the column names) or has none (NCLT's
/// ms25.csv and groundtruth_*.csv; the names are then only used in messages).
enum class CsvHeader { kRequired, kNone };

class CsvReader {
 public:
  /// Opens the file and checks that its first line is exactly the expected header (comma separated).
  CsvReader(const std::filesystem::path& path, std::vector<std::string> expected_header,
            CsvHeader header = CsvHeader::kRequired);

  /// Advances to the next non-empty row; false at the end. Throws when the field count is wrong.
  bool NextRow();
  double Double(std::size_t column) const;
  /// Like Double but "nan" (any case) is accepted and returned as NaN (NCLT ground truth starts with NaN
  /// rows).
  double DoubleOrNan(std::size_t column) const;
  std::int64_t Int64(std::size_t column) const;
  std::size_t Index(std::size_t column) const;
  std::size_t line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  [[noreturn]] void Fail(std::size_t column, const char* expected) const;

  std::filesystem::path path_;
  std::ifstream in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  std::size_t line_ = 0;
};

}  // namespace pgff::loaders
