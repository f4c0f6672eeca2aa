// Subcommands of DESIGN.md section 4 whose stages are not built yet. Each says so in one line and exits 2;
// none produces output it did not compute. They accept their future arguments so scripts fail clearly.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "commands.h"

namespace pgff::cli {

void ReportNotBuilt(Context& ctx, const std::string& name, const std::string& what) {
  fmt::print(stderr, "pgff {}: not built yet ({})\n", name, what);
  ctx.exit_code = 2;
}

namespace {

void AddNotBuilt(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                 const std::string& what) {
  CLI::App* sub = app.add_subcommand(name, description + " [not built yet]");
  // Accept any arguments so that scripts get the "not built" line rather than a parse error.
  auto args = std::make_shared<std::vector<std::string>>();
  sub->add_option("args", *args, "arguments of the future command");
  sub->allow_extras();
  sub->fallthrough(false);
  sub->callback([&ctx, name, what, args] { ReportNotBuilt(ctx, name, what); });
}

}  // namespace

void AddBenchCommand(CLI::App& app, Context& ctx) {
  AddNotBuilt(app, ctx, "bench", "the experiment suite of the paper's tables", "the experiment suite is issue 9");
}

}  // namespace pgff::cli
