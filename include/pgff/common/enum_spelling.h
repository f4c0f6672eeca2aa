// Closed choices of the parameters (DESIGN.md 8): an `enum class` with one table of its spellings next to
// it, found by argument-dependent lookup as `Spellings(E)`:
//
//   enum class LoopLoss { kCauchy, kHuber, kNone };
//   inline constexpr EnumSpelling<LoopLoss> kLoopLossSpellings[] = {
//       {LoopLoss::kCauchy, "cauchy"}, {LoopLoss::kHuber, "huber"}, {LoopLoss::kNone, "none"}};
//   constexpr auto Spellings(LoopLoss) { return std::span(kLoopLossSpellings); }
//
// The YAML loader, `pgff config dump`, config_resolved.yaml, run.json and the CLI flags all spell values
// through that table, so a spelling is written once and the core compares enums, not strings.
#pragma once

#include <fmt/format.h>

#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "pgff/common/error.h"

namespace pgff {

template <typename E>
struct EnumSpelling {
  E value;
  std::string_view spelling;
};

/// An enum with a spelling table (see the top of this file).
template <typename E>
concept SpelledEnum = std::is_enum_v<E> && requires(E e) {
  { Spellings(e) } -> std::convertible_to<std::span<const EnumSpelling<E>>>;
};

/// The table of E, in the order its values are listed to users.
template <SpelledEnum E>
constexpr std::span<const EnumSpelling<E>> SpellingTable() {
  return Spellings(E{});
}

/// Whether value is one of E's table (false only for a value made by static_cast).
template <SpelledEnum E>
constexpr bool IsSpelled(E value) {
  for (const EnumSpelling<E>& s : SpellingTable<E>()) {
    if (s.value == value) return true;
  }
  return false;
}

/// The spelling of value. A value outside the table is a bug (it cannot be parsed or defaulted).
template <SpelledEnum E>
std::string_view Spelling(E value) {
  for (const EnumSpelling<E>& s : SpellingTable<E>()) {
    if (s.value == value) return s.spelling;
  }
  PGFF_CHECK(false, "enum value {} has no spelling", static_cast<long long>(value));
  return {};
}

/// The value spelled text, if any (exact, case-sensitive match).
template <SpelledEnum E>
constexpr std::optional<E> ParseSpelling(std::string_view text) {
  for (const EnumSpelling<E>& s : SpellingTable<E>()) {
    if (s.spelling == text) return s.value;
  }
  return std::nullopt;
}

/// Every spelling of E in table order (for CLI11's IsMember).
template <SpelledEnum E>
std::vector<std::string> SpellingList() {
  std::vector<std::string> out;
  for (const EnumSpelling<E>& s : SpellingTable<E>()) out.emplace_back(s.spelling);
  return out;
}

/// "a|b|c": the allowed spellings as messages and help texts list them.
template <SpelledEnum E>
std::string JoinedSpellings() {
  return fmt::format("{}", fmt::join(SpellingList<E>(), "|"));
}

/// The message for text that is none of E's spellings: "field: must be one of a|b|c (got 'text')".
template <SpelledEnum E>
std::string UnknownSpellingMessage(std::string_view field, std::string_view text) {
  return fmt::format("{}: must be one of {} (got '{}')", field, JoinedSpellings<E>(), text);
}

/// The value spelled text; throws InputError naming field and the allowed spellings otherwise.
template <SpelledEnum E>
E ParseSpellingOrThrow(std::string_view text, std::string_view field) {
  const std::optional<E> value = ParseSpelling<E>(text);
  if (!value) throw InputError(UnknownSpellingMessage<E>(field, text));
  return *value;
}

}  // namespace pgff
