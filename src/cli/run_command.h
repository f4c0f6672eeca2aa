// `pgff run` as a function, so that `pgff demo` runs (and prints) exactly what a user's `pgff run` would.
#pragma once

#include <nlohmann/json.hpp>

#include "commands.h"
#include "pgff/app/run_folder.h"

namespace pgff::cli {

/// RunToFolder with the console of `pgff run`: warnings, mode line, progress, loop commits (--verbose)
/// and the summary lines. Returns the run.json manifest; throws InputError after writing the results
/// when the input broke mid-way.
nlohmann::json RunCommand(const RunRequest& request, Context& ctx);

}  // namespace pgff::cli
