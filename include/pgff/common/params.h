// Conventions for parameter structs (DESIGN.md 1.2): plain structs with in-class defaults, one per module,
// each with
//   std::vector<std::string> Validate() const;   // empty when valid, else "field: what is wrong" lines
//   template <class V> void VisitFields(V&& v);  // v(key, member, unit, description) for every field
// VisitFields is what the YAML loader, `pgff config dump` and config_resolved.yaml are built on, so a field
// is declared once. Supported member types: bool, int, double, std::string, Eigen::Vector3d, and closed
// choices: an enum class with a spelling table (enum_spelling.h), read and written as its spellings.
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <vector>

#include "pgff/common/enum_spelling.h"

namespace pgff {

using ValidationErrors = std::vector<std::string>;

/// Adds "field: message" to errors when ok is false.
inline void Require(ValidationErrors& errors, bool ok, std::string_view field, std::string_view message) {
  if (!ok) errors.push_back(fmt::format("{}: {}", field, message));
}

/// Requires lo <= value <= hi, naming the value found.
template <typename T>
void RequireInRange(ValidationErrors& errors, T value, T lo, T hi, std::string_view field) {
  Require(errors, value >= lo && value <= hi, field, fmt::format("must be in [{}, {}] (got {})", lo, hi, value));
}

/// Requires value > 0, naming the value found.
template <typename T>
void RequirePositive(ValidationErrors& errors, T value, std::string_view field) {
  Require(errors, value > T{0}, field, fmt::format("must be > 0 (got {})", value));
}

/// Requires a closed choice to be one of its table's values (only a static_cast can make another).
template <SpelledEnum E>
void RequireSpelled(ValidationErrors& errors, E value, std::string_view field) {
  Require(errors, IsSpelled(value), field,
          fmt::format("must be one of {} (got {})", JoinedSpellings<E>(), static_cast<long long>(value)));
}

/// Prefixes every error with "section." so messages name the full key.
inline void AppendWithPrefix(ValidationErrors& out, const ValidationErrors& in, std::string_view section) {
  for (const std::string& e : in) out.push_back(fmt::format("{}.{}", section, e));
}

}  // namespace pgff
