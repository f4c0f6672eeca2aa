// Loading of the resolved configuration (DESIGN.md 1.2): the embedded sensor presets, YAML files and
// text, the YAML dump, validation. The struct itself is the pipeline's (pgff/pipeline/config.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/pipeline/config.h"

namespace pgff {

/// Names of the built-in sensor presets (src/app/presets/*.yaml, embedded at build time).
std::vector<std::string> PresetNames();

/// The preset of a LiDAR model as a source names it: a preset name itself ("vlp16"), or the maker's
/// spelling the log and pcap readers report ("VLP-16", "HDL-32E", "HDL-64E", "OS-1-64", "OS1-64");
/// empty when there is no preset for it.
std::string PresetForModel(const std::string& lidar_model);

/// Applies the preset's keys onto config. Throws InputError for an unknown preset name.
void ApplyPreset(const std::string& name, PgffConfig& config);

/// Applies the keys of a YAML file onto config. Throws InputError naming the file and line for unknown
/// sections or keys, wrong value types, and YAML syntax errors.
void ApplyConfigFile(const std::filesystem::path& path, PgffConfig& config);

/// Applies YAML text (source_name is used in messages in place of a file name).
void ApplyConfigText(const std::string& yaml_text, const std::string& source_name, PgffConfig& config);

/// The configuration as commented YAML that ApplyConfigText reads back to the same values.
std::string DumpConfigYaml(const PgffConfig& config);

/// Throws InputError listing every validation problem, if any.
void ValidateOrThrow(const PgffConfig& config, const std::string& source_description);

}  // namespace pgff
