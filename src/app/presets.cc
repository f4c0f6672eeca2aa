#include <fmt/format.h>

#include <cctype>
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
      ApplyConfigText(std::string(presets::kPresets[i].second),
                      fmt::format("src/app/presets/{}.yaml (built-in preset)", name), config);
      return;
    }
  }
  throw InputError(fmt::format("unknown preset '{}' (presets: {})", name, fmt::join(PresetNames(), ", ")));
}

std::string PresetForModel(const std::string& lidar_model) {
  // Lower case without '-', '_' and the trailing 'E' of Velodyne's HDL names: "HDL-32E" -> "hdl32".
  const auto normal = [](std::string text) {
    std::string out;
    for (char c : text) {
      if (c != '-' && c != '_' && c != ' ')
        out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    if (out.size() > 3 && out.rfind("hdl", 0) == 0 && out.back() == 'e') out.pop_back();
    return out;
  };
  const std::string wanted = normal(lidar_model);
  if (wanted.empty()) return "";
  for (const std::string& name : PresetNames()) {
    if (normal(name) == wanted) return name;
  }
  return "";
}

}  // namespace pgff
