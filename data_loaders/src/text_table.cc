#include "text_table.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

std::vector<std::string_view> SplitWhitespace(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

bool ParseNumber(std::string_view token, double& value) {
  const std::string text(token);
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
}

}  // namespace

TextTable::TextTable(const std::filesystem::path& path, std::size_t columns, std::string layout)
    : path_(path), in_(path), columns_(columns), layout_(std::move(layout)) {
  if (!in_) throw InputError(fmt::format("{}: cannot open (expected {})", path_.string(), layout_));
}

bool TextTable::Next() {
  while (std::getline(in_, line_text_)) {
    ++line_;
    if (!line_text_.empty() && line_text_.back() == '\r') line_text_.pop_back();
    fields_ = SplitWhitespace(line_text_);
    if (fields_.empty() || fields_[0].front() == '#') continue;
    if (columns_ != 0 && fields_.size() != columns_) {
      Fail(fmt::format("expected {} fields ({}), found {}", columns_, layout_, fields_.size()));
    }
    return true;
  }
  return false;
}

double TextTable::Number(std::size_t i) const {
  double value = 0.0;
  if (!ParseNumber(fields_[i], value)) {
    Fail(fmt::format("field {} of '{}': expected a finite number, found '{}'", i + 1, layout_, fields_[i]));
  }
  return value;
}

void TextTable::Fail(std::string_view what) const {
  throw InputError(fmt::format("{}:{}: {}", path_.string(), line_, what));
}

std::map<std::string, std::vector<double>> ReadKeyedNumbers(const std::filesystem::path& path) {
  TextTable table(path, 0, "key: numbers");
  std::map<std::string, std::vector<double>> out;
  while (table.Next()) {
    const std::string_view key = table.Field(0);
    if (key.size() < 2 || key.back() != ':') continue;
    std::vector<double> numbers;
    double value = 0.0;
    bool all_numbers = true;
    for (std::size_t i = 1; i < table.Size() && all_numbers; ++i) {
      all_numbers = ParseNumber(table.Field(i), value);
      numbers.push_back(value);
    }
    if (all_numbers) out[std::string(key.substr(0, key.size() - 1))] = std::move(numbers);
  }
  return out;
}

const std::vector<double>& RequireKey(const std::map<std::string, std::vector<double>>& table,
                                      const std::string& key, std::size_t count,
                                      const std::filesystem::path& path) {
  const auto it = table.find(key);
  if (it == table.end()) {
    throw InputError(
        fmt::format("{}: expected a line '{}: <{} numbers>', found none", path.string(), key, count));
  }
  if (it->second.size() != count) {
    throw InputError(
        fmt::format("{}: '{}' has {} numbers, expected {}", path.string(), key, it->second.size(), count));
  }
  return it->second;
}

}  // namespace pgff::loaders
