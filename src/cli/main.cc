// The `pgff` binary: CLI11 subcommands of DESIGN.md section 4. Exit codes: 0 ok, 1 runtime failure,
// 2 bad arguments, configuration or input (the message says what).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.h"
#include "pgff/common/error.h"
#include "pgff/common/version.h"

int main(int argc, char** argv) {
  CLI::App app{"pgff: offline LiDAR-inertial mapping with Particle-Guided Feature Fusion", "pgff"};
  app.set_version_flag("--version", fmt::format("pgff {}", pgff::VersionString()));
  pgff::cli::Context ctx;
  ctx.argv.assign(argv, argv + argc);
  app.add_flag("-q,--quiet", ctx.quiet, "no progress output");
  app.add_flag("-v,--verbose", ctx.verbose, "more log output");
  app.require_subcommand(1);
  app.fallthrough();

  pgff::cli::AddRunCommand(app, ctx);
  pgff::cli::AddSimulateCommand(app, ctx);
  pgff::cli::AddEvalCommand(app, ctx);
  pgff::cli::AddInspectCommand(app, ctx);
  pgff::cli::AddRenderCommand(app, ctx);
  pgff::cli::AddReportCommand(app, ctx);
  pgff::cli::AddBenchCommand(app, ctx);
  pgff::cli::AddDemoCommand(app, ctx);
  pgff::cli::AddConfigCommand(app, ctx);
  pgff::cli::AddBatchCommand(app, ctx);
  pgff::cli::AddMergeCommand(app, ctx);
  pgff::cli::AddViewCommand(app, ctx);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const pgff::InputError& e) {
    fmt::print(stderr, "pgff: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "pgff: failed: {}\n", e.what());
    return 1;
  }
  return ctx.exit_code;
}
