// The flags that say how to read an input (loaders::LoaderOptions), shared by `pgff run` and `pgff inspect`
// so that both read a log the same way.
#pragma once

#include <CLI/CLI.hpp>

#include "pgff/loaders/open_sequence.h"

namespace pgff::cli {

void AddLoaderFlags(CLI::App& sub, loaders::LoaderOptions& options);

}  // namespace pgff::cli
