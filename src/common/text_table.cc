#include "pgff/common/text_table.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff {

namespace {

void SplitFields(std::string_view text, std::vector<std::string_view>& fields) {
  fields.clear();
  constexpr std::string_view kBlanks = " \t\r\v\f";
  std::size_t pos = text.find_first_not_of(kBlanks);
  while (pos != std::string_view::npos) {
    const std::size_t end = text.find_first_of(kBlanks, pos);
    fields.push_back(text.substr(pos, end == std::string_view::npos ? text.npos : end - pos));
    pos = end == std::string_view::npos ? end : text.find_first_not_of(kBlanks, end);
  }
}

// The message for a file that cannot be opened names what it should hold when the caller said so.
std::string CannotOpen(const std::filesystem::path& path, const std::string& layout) {
  if (layout.empty()) return fmt::format("{}: cannot open the file for reading", path.string());
  return fmt::format("{}: cannot open (expected {})", path.string(), layout);
}

}  // namespace

TextTable::TextTable(const std::filesystem::path& path, std::size_t columns, std::string layout)
    : path_(path), columns_(columns), layout_(std::move(layout)) {
  // An ifstream opens a folder and then reads nothing, a FIFO blocks and /dev/zero never ends: refuse
  // anything but a regular file by name instead.
  if (std::filesystem::is_directory(path_))
    throw InputError(fmt::format("{}: expected a file, found a folder", path_.string()));
  if (std::filesystem::exists(path_)) RequireRegularFile(path_);
  in_.open(path_);
  if (!in_) throw InputError(CannotOpen(path_, layout_));
}

bool TextTable::Next() {
  while (std::getline(in_, line_text_)) {
    ++line_;
    if (!line_text_.empty() && line_text_.back() == '\r') line_text_.pop_back();
    SplitFields(line_text_, fields_);
    if (fields_.empty() || fields_.front().front() == '#') {
      ++skipped_lines_;
      continue;
    }
    if (columns_ != 0 && fields_.size() != columns_) {
      Fail(fmt::format("expected {} fields ({}), found {}", columns_, layout_, fields_.size()));
    }
    return true;
  }
  if (in_.bad()) throw InputError(fmt::format("{}:{}: read error", path_.string(), line_ + 1));
  return false;
}

double TextTable::Number(std::size_t i) const {
  const std::optional<double> value = ParseDouble(fields_[i]);
  if (value) return *value;
  if (layout_.empty())
    Fail(fmt::format("expected a number in the {} field, found '{}'", Ordinal(i + 1), fields_[i]));
  Fail(fmt::format("field {} of '{}': expected a finite number, found '{}'", i + 1, layout_, fields_[i]));
}

void TextTable::Fail(std::string_view what) const {
  Fail(line_, what);
}

void TextTable::Fail(std::size_t line_number, std::string_view what) const {
  throw InputError(fmt::format("{}:{}: {}", path_.string(), line_number, what));
}

std::optional<double> ParseDouble(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string Ordinal(std::size_t n) {
  const std::size_t tens = n % 100;
  const std::size_t ones = n % 10;
  const char* suffix = "th";
  if (tens < 11 || tens > 13) {
    if (ones == 1) suffix = "st";
    if (ones == 2) suffix = "nd";
    if (ones == 3) suffix = "rd";
  }
  return fmt::format("{}{}", n, suffix);
}

}  // namespace pgff
