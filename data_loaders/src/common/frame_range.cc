// --frames A:B (open_sequence.h).
#include <fmt/format.h>

#include <charconv>

#include "pgff/common/error.h"
#include "pgff/loaders/open_sequence.h"

namespace pgff::loaders {

namespace {

std::optional<std::size_t> ParseIndex(std::string_view text, std::string_view whole) {
  if (text.empty()) return std::nullopt;
  std::size_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    throw InputError(
        fmt::format("--frames '{}': expected A:B with non-negative integers (either may be left out), "
                    "found '{}'",
                    whole, text));
  }
  return value;
}

}  // namespace

FrameRange FrameRange::Parse(std::string_view text) {
  FrameRange range;
  if (text.empty()) return range;
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    throw InputError(
        fmt::format("--frames '{}': expected A:B (half-open, e.g. 100:200, 100: or :200)", text));
  }
  range.first = ParseIndex(text.substr(0, colon), text).value_or(0);
  range.end = ParseIndex(text.substr(colon + 1), text);
  if (range.end && *range.end <= range.first) {
    throw InputError(fmt::format("--frames '{}': the end {} must be after the first frame {}", text,
                                 *range.end, range.first));
  }
  return range;
}

std::string FrameRange::ToString() const {
  return end ? fmt::format("{}:{}", first, *end) : fmt::format("{}:", first);
}

}  // namespace pgff::loaders
