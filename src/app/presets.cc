#include <fmt/format.h>

#include <string_view>
#include <utility>

#include "pgff/app/config_loader.h"
#include "pgff/common/error.h"

namespace pgff {

namespace presets {
extern const std::pair<std::string_view, std::string_view> kPresets[];
extern const int kNumPresets;
}  // namespace presets

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (int i = 0; i < presets::kNumPresets; ++i) names.emplace_back(presets::kPresets[i].first);
  return names;
}

void ApplyPreset(const std::string& name, PgffConfig& config) {
  for (int i = 0; i < presets::kNumPresets; ++i) {
    if (presets::kPresets[i].first == name) {
      ApplyConfigText(std::string(presets::kPresets[i].second), fmt::format("src/app/presets/{}.yaml (built-in preset)", name), config);
      return;
    }
  }
  throw InputError(fmt::format("unknown preset '{}' (presets: {})", name, fmt::join(PresetNames(), ", ")));
}

}  // namespace pgff
