// The one CSV reader of pgff: comma-separated, fields optionally in double quotes (a quoted field may hold
// commas). CsvTable reads a whole file with any header (the files pgff writes: frames.csv, loops.csv,
// loop_edges.csv, ground-truth loop lists); CsvReader streams a file whose columns are fixed (the loaders'
// imu.csv, frames.csv, NCLT's ms25.csv and ground truth), so memory does not grow with the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pgff {

/// One line split at the commas outside double quotes; the quotes are removed and '\r' is dropped.
/// An empty line is one empty field.
std::vector<std::string> SplitCsvLine(const std::string& line);

struct CsvTable {
  std::filesystem::path path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< as split, any number of fields; empty lines skipped
  std::vector<int> line_numbers;               ///< 1-based file line of each row (the header is line 1)

  /// Index of the header column `name`, -1 when absent.
  int Column(const std::string& name) const;
  /// Field `column` of row `row`, "" when the row is shorter or column < 0.
  const std::string& Field(std::size_t row, int column) const;
  /// Field as a number; InputError naming the file, the line and the column when it is not one.
  double Number(std::size_t row, int column) const;
  /// Field as an integer (exact for 64-bit nanosecond stamps, which a double is not); errors as Number.
  long long Integer(std::size_t row, int column) const;
};

/// Reads a CSV file with a header. InputError naming the file when it cannot be opened or has no header.
CsvTable ReadCsvTable(const std::filesystem::path& path);

/// Whether the file starts with a header line (checked against the column names) or has none (NCLT's
/// ms25.csv and groundtruth_*.csv; the names are then only used in messages).
enum class CsvHeader { kRequired, kNone };

/// Strict streaming reader: a header that must match, exactly as many fields per row as columns, typed
/// access whose errors are InputError "file:line: column 'name': expected ..., found '...'".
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

}  // namespace pgff
