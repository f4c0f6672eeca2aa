// A results table of `pgff bench` with its three renderings: markdown (tables.md), CSV and JSON. Cells are
// JSON values: a number, a string (text, or "failed: reason"), {"mean", "std", "n"} for mean ± std, or
// null (not applicable, shown as "–"). Rendering is a pure function of the cells, so equal tables give
// byte-identical files; the CSV and JSON files hold numbers to 6 significant digits.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgff::experiments {

enum class CellKind {
  kText,     ///< shown as is
  kInt,      ///< integer count (a mean over runs is shown with one decimal when it is not whole)
  kNumber,   ///< fixed-point with `precision` decimals
  kMeanStd,  ///< {"mean", "std", "n"}: "0.123 ± 0.010"
  kPercent,  ///< a fraction shown as a signed percentage: 0.123 -> "+12.3%"
  kPValue,   ///< "<0.001" or three decimals
};

struct Column {
  std::string key;     ///< JSON key and CSV header (mean ± std cells: key_mean, key_std, key_n)
  std::string header;  ///< markdown header
  CellKind kind = CellKind::kNumber;
  int precision = 3;
  bool timing = false;  ///< wall-clock values: the only cells that differ between identical suites
};

/// The columns of the tables: text, and numbers of `kind` (timing: wall-clock values).
inline Column TextColumn(const std::string& key, const std::string& header) {
  return {key, header, CellKind::kText, 0, false};
}
inline Column NumberColumn(const std::string& key, const std::string& header, int precision,
                           CellKind kind = CellKind::kNumber, bool timing = false) {
  return {key, header, kind, precision, timing};
}

struct Table {
  std::string id;     ///< file stem, e.g. "table3_odometry"
  std::string title;  ///< e.g. "Table 3. Odometry accuracy"
  std::vector<Column> columns;
  std::vector<nlohmann::json> rows;  ///< objects keyed by Column::key; a missing key is null
  std::vector<std::string> notes;

  std::string ToMarkdown() const;
  std::string ToCsv() const;
  nlohmann::json ToJson() const;
};

/// The markdown text of one cell.
std::string FormatCell(const Column& column, const nlohmann::json& value);

/// {"mean", "std", "n"} of values: sample standard deviation (n - 1), 0 for one value; null when empty.
nlohmann::json MeanStd(const std::vector<double>& values);

}  // namespace pgff::experiments
