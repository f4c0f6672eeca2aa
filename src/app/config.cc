#include "pgff/app/config_loader.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <sstream>
#include <type_traits>

#include "pgff/common/error.h"
#include "pgff/common/version.h"

namespace pgff {

ValidationErrors RunParams::Validate() const {
  ValidationErrors e;
  RequireSpelled(e, method, "method");
  RequireSpelled(e, mode, "mode");
  Require(e, seed >= 0, "seed", fmt::format("must be >= 0 (got {})", seed));
  RequireInRange(e, threads, 0, 256, "threads");
  return e;
}

ValidationErrors PgffConfig::Validate() const {
  ValidationErrors all;
  PgffConfig copy = *this;  // VisitSections is non-const (the loader writes through it)
  copy.VisitSections([&all](const char* name, const auto& section) {
    AppendWithPrefix(all, section.Validate(), name);
  });
  return all;
}

void ValidateOrThrow(const PgffConfig& config, const std::string& source_description) {
  const ValidationErrors errors = config.Validate();
  if (errors.empty()) return;
  throw InputError(fmt::format("invalid configuration ({}): {}", source_description, fmt::join(errors, "; ")));
}

namespace {

std::string FormatValue(bool value) { return value ? "true" : "false"; }
std::string FormatValue(int value) { return fmt::format("{}", value); }
std::string FormatValue(double value) {
  std::string text = fmt::format("{}", value);  // shortest round-trip representation
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}
std::string FormatValue(const std::string& value) { return fmt::format("\"{}\"", value); }
template <SpelledEnum E>
std::string FormatValue(E value) {
  return FormatValue(std::string(Spelling(value)));  // spelled as the string it replaced
}
std::string FormatValue(const Eigen::Vector3d& value) {
  return fmt::format("[{}, {}, {}]", FormatValue(value.x()), FormatValue(value.y()), FormatValue(value.z()));
}

}  // namespace

std::string DumpConfigYaml(const PgffConfig& config) {
  std::ostringstream out;
  out << fmt::format("# pgff {} resolved configuration. Units and meaning after each key.\n", VersionString());
  PgffConfig copy = config;
  copy.VisitSections([&out](const char* section_name, auto& section) {
    out << '\n' << section_name << ":\n";
    section.VisitFields([&out](const char* key, const auto& value, const char* unit, const char* what) {
      const std::string unit_text = std::string(unit).empty() ? "" : fmt::format(" [{}]", unit);
      out << fmt::format("  {}: {}  # {}{}\n", key, FormatValue(value), what, unit_text);
    });
  });
  return out.str();
}

}  // namespace pgff
