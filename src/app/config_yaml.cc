// YAML -> PgffConfig. Strict keys (cartographer style): an unknown section or key is an error naming the
// file, the line and the keys that are allowed there.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cctype>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "pgff/app/config_loader.h"
#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff {

namespace {

struct Source {
  const std::string& name;
  std::string Where(const YAML::Node& node) const {
    return fmt::format("{}:{}", name, node.Mark().line + 1);  // yaml-cpp lines are 0-based
  }
};

template <typename T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  if constexpr (std::is_same_v<T, int>) return "an integer";
  if constexpr (std::is_same_v<T, double>) return "a number";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  return "a value";
}

template <typename T>
void ReadScalar(const YAML::Node& node, T& value, const std::string& key, const Source& src) {
  if (!node.IsScalar()) {
    throw InputError(fmt::format("{}: {}: expected {}, found a {}", src.Where(node), key, TypeName<T>(),
                                 node.IsSequence() ? "list" : "map"));
  }
  try {
    value = node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(
        fmt::format("{}: {}: expected {}, found '{}'", src.Where(node), key, TypeName<T>(), node.Scalar()));
  }
}

template <typename T>
concept PlainScalar = std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, double> ||
    std::is_same_v<T, std::string>;

template <PlainScalar T>
void ReadValue(const YAML::Node& node, T& value, const std::string& key, const Source& src) {
  ReadScalar(node, value, key, src);
}
// A closed choice: one of the spellings of its table, else an error naming the key and the spellings.
template <SpelledEnum E>
void ReadValue(const YAML::Node& node, E& value, const std::string& key, const Source& src) {
  std::string text;
  ReadScalar(node, text, key, src);
  const std::optional<E> parsed = ParseSpelling<E>(text);
  if (!parsed) throw InputError(fmt::format("{}: {}", src.Where(node), UnknownSpellingMessage<E>(key, text)));
  value = *parsed;
}
void ReadValue(const YAML::Node& node, Eigen::Vector3d& value, const std::string& key, const Source& src) {
  if (!node.IsSequence() || node.size() != 3) {
    throw InputError(fmt::format("{}: {}: expected a list of 3 numbers [x, y, z]", src.Where(node), key));
  }
  for (int i = 0; i < 3; ++i) ReadScalar(node[i], value[i], fmt::format("{}[{}]", key, i), src);
}

// A map key as text; a key that is itself a list or a map ({[a]: 1}) is an input error, not a yaml-cpp
// conversion exception (found by fuzz_config).
std::string KeyText(const YAML::Node& key, const Source& src) {
  if (!key.IsScalar())
    throw InputError(fmt::format("{}: a key must be a name, found a {}", src.Where(key),
                                 key.IsSequence() ? "list" : "map"));
  return key.Scalar();
}

// yaml-cpp keeps both entries of a repeated key and a lookup sees only one: a repeated key is an error,
// not a silently dropped value.
void RequireFirst(std::set<std::string>& seen, const std::string& key, const std::string& full_key,
                  const YAML::Node& node, const Source& src) {
  if (!seen.insert(key).second) {
    throw InputError(
        fmt::format("{}: duplicate key '{}' (each key may appear once)", src.Where(node), full_key));
  }
}

template <typename Section>
void ApplySection(const YAML::Node& map, const char* section_name, Section& section, const Source& src) {
  if (!map.IsMap()) {
    throw InputError(
        fmt::format("{}: section '{}' must be a map of key: value", src.Where(map), section_name));
  }
  std::set<std::string> seen;
  for (const auto& entry : map) {
    const std::string key = KeyText(entry.first, src);
    RequireFirst(seen, key, fmt::format("{}.{}", section_name, key), entry.first, src);
    bool found = false;
    std::vector<std::string> known;
    section.VisitFields([&](const char* name, auto& value, const char*, const char*) {
      known.emplace_back(name);
      if (key != name) return;
      found = true;
      ReadValue(entry.second, value, fmt::format("{}.{}", section_name, key), src);
    });
    if (!found) {
      throw InputError(fmt::format("{}: unknown key '{}.{}' (keys of '{}': {})", src.Where(entry.first),
                                   section_name, key, section_name, fmt::join(known, ", ")));
    }
  }
}

// The first line that is neither blank nor a comment.
std::optional<std::size_t> FirstContentLine(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#' && line.rfind("---", 0) != 0 &&
        line.rfind("...", 0) != 0) {
      return number;
    }
  }
  return std::nullopt;
}

// The line of a second document's marker: "---" after the first document began (its own "---" or any
// content), or content after a "..." end marker. yaml-cpp 0.7's LoadAll, which would count documents,
// loops forever on some inputs (found by fuzz_config: 23 bytes hung `pgff config dump --config`).
std::optional<std::size_t> SecondDocumentLine(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  bool started = false, ended = false;
  while (std::getline(in, line)) {
    ++number;
    const bool marker =
        line.rfind("---", 0) == 0 && (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    if (marker) {
      if (started) return number;
      started = true;
      continue;
    }
    if (line.rfind("...", 0) == 0) {
      ended = started;
      continue;
    }
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (ended) return number;
    started = true;
  }
  return std::nullopt;
}

}  // namespace

void ApplyConfigText(const std::string& yaml_text, const std::string& source_name, PgffConfig& config) {
  YAML::Node root;
  try {
    if (const std::optional<std::size_t> line = SecondDocumentLine(yaml_text)) {
      throw InputError(
          fmt::format("{}:{}: a second YAML document ('---'); a config file holds one", source_name, *line));
    }
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}:{}: YAML syntax error: {}", source_name, e.mark.line + 1, e.msg));
  }
  if (root.IsNull()) {
    // yaml-cpp gives up silently on some byte sequences (invalid UTF-8 in a comment, found by fuzz_config):
    // text with content that reads as nothing is an error, not an empty configuration.
    if (const std::optional<std::size_t> line = FirstContentLine(yaml_text)) {
      throw InputError(fmt::format("{}:{}: no YAML could be read from here on (is the file UTF-8 text?)",
                                   source_name, *line));
    }
    return;  // empty file, or comments only: nothing to change
  }
  const Source src{source_name};
  if (!root.IsMap())
    throw InputError(fmt::format("{}: the top level must be a map of sections", src.Where(root)));
  std::set<std::string> seen;
  for (const auto& entry : root) {
    const std::string name = KeyText(entry.first, src);
    RequireFirst(seen, name, name, entry.first, src);
    bool found = false;
    std::vector<std::string> known;
    config.VisitSections([&](const char* section_name, auto& section) {
      known.emplace_back(section_name);
      if (name != section_name) return;
      found = true;
      ApplySection(entry.second, section_name, section, src);
    });
    if (!found) {
      throw InputError(fmt::format("{}: unknown section '{}' (sections: {})", src.Where(entry.first), name,
                                   fmt::join(known, ", ")));
    }
  }
}

void ApplyConfigFile(const std::filesystem::path& path, PgffConfig& config) {
  // A config is a few kB; yaml-cpp holds a node per scalar (a 60 MB file took 2.7 GB).
  constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;
  RequireFileAtMost(path, kMaxConfigBytes, "a config file");
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the config file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  ApplyConfigText(text.str(), path.string(), config);
}

}  // namespace pgff
