// Reading the CSV files pgff writes (frames.csv, loops.csv, loop_edges.csv, ground-truth loop lists):
// comma-separated, a header line first, fields optionally in double quotes (a quoted field may hold commas).
#pragma once

#include <filesystem>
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

}  // namespace pgff
