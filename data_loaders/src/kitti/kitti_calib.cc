#include "kitti/kitti_calib.h"

#include <fmt/format.h>

#include <optional>

#include "pgff/common/error.h"
#include "pgff/common/text_table.h"

namespace pgff::loaders {

std::map<std::string, std::vector<double>> ReadKeyedNumbers(const std::filesystem::path& path) {
  TextTable table(path, 0, "key: numbers");
  std::map<std::string, std::vector<double>> out;
  while (table.Next()) {
    const std::string_view key = table.Field(0);
    if (key.size() < 2 || key.back() != ':') continue;
    std::vector<double> numbers;
    bool all_numbers = true;
    for (std::size_t i = 1; i < table.Size() && all_numbers; ++i) {
      const std::optional<double> value = ParseDouble(table.Field(i));
      all_numbers = value.has_value();
      numbers.push_back(value.value_or(0.0));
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
