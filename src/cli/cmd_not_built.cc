// Subcommands of DESIGN.md section 4 whose stages are not built yet say so in one line and exit 2; none
// produces output it did not compute. Every subcommand of DESIGN.md is built today (`pgff bench`, the
// last one, is cmd_bench.cc); ReportNotBuilt stays for stages that come later.
#include <fmt/format.h>

#include <string>

#include "commands.h"

namespace pgff::cli {

void ReportNotBuilt(Context& ctx, const std::string& name, const std::string& what) {
  fmt::print(stderr, "pgff {}: not built yet ({})\n", name, what);
  ctx.exit_code = 2;
}

}  // namespace pgff::cli
