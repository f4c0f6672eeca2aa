// `pgff demo [--out DIR]`: the embedded default. The full job (simulate ~60 s with a corridor and a loop,
// run pgff with deferred loop closure, write map.ply and the report) needs issues 3-9. Until then it runs
// what exists: it resolves and validates the default configuration and writes it to the results folder,
// then says which stages are missing and exits 2. It fabricates nothing.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "commands.h"
#include "pgff/app/config.h"
#include "pgff/common/error.h"

namespace pgff::cli {

void AddDemoCommand(CLI::App& app, Context& ctx) {
  CLI::App* demo = app.add_subcommand("demo", "simulate a short sequence, map it and write the report");
  auto out = std::make_shared<std::string>("pgff_demo");
  demo->add_option("--out", *out, "results folder")->capture_default_str();
  demo->callback([&ctx, out] {
    PgffConfig config;
    ApplyPreset("hdl32", config);
    ValidateOrThrow(config, "demo defaults");
    const std::filesystem::path dir(*out);
    std::filesystem::create_directories(dir);
    const std::filesystem::path config_path = dir / "config_resolved.yaml";
    std::ofstream file(config_path);
    if (!(file << DumpConfigYaml(config))) {
      throw RuntimeError(fmt::format("{}: cannot write the resolved configuration", config_path.string()));
    }
    fmt::print("pgff demo: wrote {} (hdl32 preset, validated)\n", config_path.string());
    ReportNotBuilt(ctx, "demo", "simulate, run and report stages are issues 3-9; no results were faked");
  });
}

}  // namespace pgff::cli
