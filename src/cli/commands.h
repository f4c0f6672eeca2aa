// Subcommand registration for the `pgff` binary. Each Add*Command registers one CLI11 subcommand whose
// callback stores its exit code in the shared context. Callbacks throw pgff::InputError for bad input
// (main prints it as one line, exit 2) and std::exception for runtime failures (exit 1).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pgff::cli {

struct Context {
  bool quiet = false;
  bool verbose = false;
  int exit_code = 0;
  std::vector<std::string> argv;  ///< the command line, for run manifests
};

void AddRunCommand(CLI::App& app, Context& ctx);
void AddSimulateCommand(CLI::App& app, Context& ctx);
void AddEvalCommand(CLI::App& app, Context& ctx);
/// `eval run` under the eval subcommand (cmd_eval_run.cc).
void AddEvalRunCommand(CLI::App& eval_app, Context& ctx);
/// `pgff eval drift-fit DIR... [--test DIR...]` (cmd_eval_run.cc).
void AddEvalDriftFitCommand(CLI::App& eval_app, Context& ctx);
void AddInspectCommand(CLI::App& app, Context& ctx);
void AddRenderCommand(CLI::App& app, Context& ctx);
void AddReportCommand(CLI::App& app, Context& ctx);
void AddBenchCommand(CLI::App& app, Context& ctx);
void AddDemoCommand(CLI::App& app, Context& ctx);
void AddConfigCommand(CLI::App& app, Context& ctx);
void AddBatchCommand(CLI::App& app, Context& ctx);
/// `pgff merge DIR... --out MERGED` (cmd_merge.cc).
void AddMergeCommand(CLI::App& app, Context& ctx);
/// `pgff view` (cmd_view.cc); says so when pgff was built without the viewer.
void AddViewCommand(CLI::App& app, Context& ctx);

}  // namespace pgff::cli
