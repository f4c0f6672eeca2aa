// `pgff config dump [--preset NAME] [--config FILE]`: the resolved configuration as YAML.
#include <fmt/format.h>

#include "commands.h"
#include "pgff/app/config_loader.h"

namespace pgff::cli {

void AddConfigCommand(CLI::App& app, Context& ctx) {
  CLI::App* config_cmd = app.add_subcommand("config", "configuration tools");
  config_cmd->require_subcommand(1);
  CLI::App* dump = config_cmd->add_subcommand("dump", "print the resolved configuration as YAML");
  auto preset = std::make_shared<std::string>();
  auto file = std::make_shared<std::string>();
  dump->add_option("--preset", *preset, "sensor preset: " + fmt::format("{}", fmt::join(PresetNames(), "|")));
  dump->add_option("--config", *file, "YAML config file applied after the preset")->check(CLI::ExistingFile);
  dump->callback([&ctx, preset, file] {
    PgffConfig config;
    if (!preset->empty()) ApplyPreset(*preset, config);
    if (!file->empty()) ApplyConfigFile(*file, config);
    ValidateOrThrow(config, file->empty() ? "defaults" : *file);
    fmt::print("{}", DumpConfigYaml(config));
    ctx.exit_code = 0;
  });
}

}  // namespace pgff::cli
