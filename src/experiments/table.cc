#include "pgff/experiments/table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <numeric>

namespace pgff::experiments {

namespace {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Numbers in the files: 6 significant digits (full precision stays in the run folders), so that noise in
// the last bits of a result could not make two suites' tables differ.
std::string CsvValue(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return CsvField(v.get<std::string>());
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return CsvField(v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

nlohmann::json Rounded(const nlohmann::json& v) {
  if (v.is_number_float()) return std::stod(fmt::format("{:.6g}", v.get<double>()));
  if (!v.is_object()) return v;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : v.items()) out[key] = Rounded(value);
  return out;
}

std::string Fixed(double v, int precision) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.{}f}", v, precision);
}

}  // namespace

nlohmann::json MeanStd(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  const double n = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  const double std = values.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  return {{"mean", mean}, {"std", std}, {"n", values.size()}};
}

std::string FormatCell(const Column& c, const nlohmann::json& v) {
  if (v.is_null()) return "–";
  if (v.is_string()) return v.get<std::string>();
  switch (c.kind) {
    case CellKind::kText:
      return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    case CellKind::kInt: {
      const double x = v.get<double>();
      return x == std::round(x) ? fmt::format("{:.0f}", x) : fmt::format("{:.1f}", x);
    }
    case CellKind::kNumber:
      return Fixed(v.get<double>(), c.precision);
    case CellKind::kMeanStd:
      if (!v.is_object()) return Fixed(v.get<double>(), c.precision);
      return fmt::format("{} ± {}", Fixed(v["mean"].get<double>(), c.precision),
                         Fixed(v["std"].get<double>(), c.precision));
    case CellKind::kPercent:
      return std::isfinite(v.get<double>()) ? fmt::format("{:+.{}f}%", 100.0 * v.get<double>(), c.precision)
                                            : "–";
    case CellKind::kPValue: {
      const double p = v.get<double>();
      return p < 0.001 ? std::string("<0.001") : fmt::format("{:.3f}", p);
    }
  }
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string Table::ToMarkdown() const {
  std::string out = fmt::format("### {}\n\n|", title);
  std::string rule = "|";
  for (const Column& c : columns) {
    out += fmt::format(" {} |", c.header);
    rule += c.kind == CellKind::kText ? "---|" : "---:|";
  }
  out += "\n" + rule + "\n";
  for (const nlohmann::json& row : rows) {
    out += "|";
    for (const Column& c : columns) {
      out += fmt::format(" {} |", FormatCell(c, row.contains(c.key) ? row[c.key] : nlohmann::json()));
    }
    out += "\n";
  }
  if (!notes.empty()) out += "\n";
  for (const std::string& n : notes) out += fmt::format("- {}\n", n);
  return out + "\n";
}

std::string Table::ToCsv() const {
  std::vector<std::string> header;
  for (const Column& c : columns) {
    if (c.kind == CellKind::kMeanStd) {
      for (const char* part : {"_mean", "_std", "_n"}) header.push_back(c.key + part);
    } else {
      header.push_back(c.key);
    }
  }
  std::string out = fmt::format("{}\n", fmt::join(header, ","));
  for (const nlohmann::json& row : rows) {
    std::vector<std::string> fields;
    for (const Column& c : columns) {
      const nlohmann::json v = row.contains(c.key) ? row[c.key] : nlohmann::json();
      if (c.kind != CellKind::kMeanStd) {
        fields.push_back(CsvValue(v));
      } else if (v.is_object()) {
        for (const char* part : {"mean", "std", "n"}) fields.push_back(CsvValue(v[part]));
      } else {
        fields.insert(fields.end(), {CsvValue(v), "", ""});  // a failure text or null in the mean column
      }
    }
    out += fmt::format("{}\n", fmt::join(fields, ","));
  }
  return out;
}

nlohmann::json Table::ToJson() const {
  nlohmann::json j = {{"id", id},
                      {"title", title},
                      {"columns", nlohmann::json::array()},
                      {"rows", nlohmann::json::array()},
                      {"notes", notes}};
  for (const nlohmann::json& row : rows) j["rows"].push_back(Rounded(row));
  for (const Column& c : columns) {
    j["columns"].push_back({{"key", c.key}, {"header", c.header}, {"timing", c.timing}});
  }
  return j;
}

}  // namespace pgff::experiments
